#include "tree_xml.h"

#include <expat.h>

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <utility>

namespace cramq::btcpp {

namespace {

struct RawNode {
  std::string element;
  std::map<std::string, std::string> attributes;
  std::string instance;  // _fullpath of the <BehaviorTree> that holds it ("" for the main tree)
  int parent = -1;       // index of the enclosing node element, -1 at the top of a <BehaviorTree>
};

struct ParseState {
  std::vector<RawNode> nodes;
  std::vector<std::pair<std::string, int>> instance_roots;   // (_fullpath, first node index)
  std::map<std::string, std::set<std::string>> input_ports;  // model: ID -> input and inout ports
  // Where we are: 0 outside, 1 in <root>, 2 in <BehaviorTree>, 3 in <TreeNodesModel>.
  int depth_kind = 0;
  std::string instance;
  std::vector<int> open;  // node indexes of the open node elements
  std::string model_id;   // the model entry being read
  int model_depth = 0;
  int skip_depth = 0;  // inside elements we ignore
};

void XMLCALL on_start(void* data, const XML_Char* name, const XML_Char** atts) {
  auto& s = *static_cast<ParseState*>(data);
  std::map<std::string, std::string> attributes;
  for (int i = 0; atts[i] != nullptr; i += 2) attributes[atts[i]] = atts[i + 1];
  const std::string element = name;
  if (s.skip_depth > 0) {
    ++s.skip_depth;
    return;
  }
  if (s.depth_kind == 0) {
    s.depth_kind = element == "root" ? 1 : 0;
    if (s.depth_kind == 0) s.skip_depth = 1;
    return;
  }
  if (s.depth_kind == 1) {
    if (element == "BehaviorTree") {
      s.depth_kind = 2;
      s.instance = attributes.count("_fullpath") ? attributes["_fullpath"] : std::string();
      s.instance_roots.emplace_back(s.instance, static_cast<int>(s.nodes.size()));
    } else if (element == "TreeNodesModel") {
      s.depth_kind = 3;
      s.model_depth = 0;
    } else {
      s.skip_depth = 1;
    }
    return;
  }
  if (s.depth_kind == 2) {
    RawNode node;
    node.element = element;
    node.attributes = std::move(attributes);
    node.instance = s.instance;
    node.parent = s.open.empty() ? -1 : s.open.back();
    s.open.push_back(static_cast<int>(s.nodes.size()));
    s.nodes.push_back(std::move(node));
    return;
  }
  // TreeNodesModel: <Action ID="X"><input_port name="p"/>...</Action>
  ++s.model_depth;
  if (s.model_depth == 1) {
    s.model_id = attributes.count("ID") ? attributes["ID"] : element;
    s.input_ports[s.model_id];
  } else if (s.model_depth == 2 && (element == "input_port" || element == "inout_port") &&
             attributes.count("name")) {
    s.input_ports[s.model_id].insert(attributes["name"]);
  }
}

void XMLCALL on_end(void* data, const XML_Char* /*name*/) {
  auto& s = *static_cast<ParseState*>(data);
  if (s.skip_depth > 0) {
    --s.skip_depth;
    return;
  }
  if (s.depth_kind == 2) {
    if (s.open.empty()) {
      s.depth_kind = 1;
    } else {
      s.open.pop_back();
    }
  } else if (s.depth_kind == 3) {
    if (s.model_depth == 0) {
      s.depth_kind = 1;
    } else {
      --s.model_depth;
    }
  } else if (s.depth_kind == 1) {
    s.depth_kind = 0;
  }
}

bool reserved_attribute(const std::string& name) {
  return name == "name" || name == "ID" || name.empty() || name[0] == '_';
}

// "{key}" -> key; "{=}" -> the port's own name; anything else is a literal.
bool reference_key(const std::string& value, const std::string& port, std::string& key) {
  if (value.size() < 3 || value.front() != '{' || value.back() != '}') return false;
  key = value.substr(1, value.size() - 2);
  if (key == "=") key = port;
  return true;
}

}  // namespace

Result<Tree> parse_tree_xml(std::string_view xml) {
  ParseState state;
  XML_Parser parser = XML_ParserCreate("UTF-8");
  if (parser == nullptr) return Status::internal("tree XML: cannot create an XML parser");
  XML_SetUserData(parser, &state);
  XML_SetElementHandler(parser, on_start, on_end);
  const auto status = XML_Parse(parser, xml.data(), static_cast<int>(xml.size()), XML_TRUE);
  if (status != XML_STATUS_OK) {
    std::string message = "tree XML: " + std::to_string(XML_GetCurrentLineNumber(parser)) + ":" +
                          std::to_string(XML_GetCurrentColumnNumber(parser) + 1) + ": " +
                          XML_ErrorString(XML_GetErrorCode(parser));
    XML_ParserFree(parser);
    return Status::corruption(message);
  }
  XML_ParserFree(parser);
  if (state.instance_roots.empty() || state.nodes.empty()) {
    return Status::corruption("tree XML: no <BehaviorTree> with nodes");
  }

  Tree tree;
  tree.nodes.resize(state.nodes.size());
  std::map<std::string, int> subtree_by_path;  // SubTree node's _fullpath -> node index
  for (std::size_t i = 0; i < state.nodes.size(); ++i) {
    const RawNode& raw = state.nodes[i];
    TreeNode& node = tree.nodes[i];
    auto attr = [&raw](const char* key) {
      auto it = raw.attributes.find(key);
      return it == raw.attributes.end() ? std::string() : it->second;
    };
    const std::string uid = attr("_uid");
    char* end = nullptr;
    const unsigned long value = std::strtoul(uid.c_str(), &end, 10);
    if (uid.empty() || *end != '\0' || value > 0xffff) {
      return Status::corruption("tree XML: <" + raw.element + "> without a valid _uid");
    }
    node.uid = static_cast<std::uint16_t>(value);
    node.subtree = raw.element == "SubTree";
    node.id = raw.attributes.count("ID") ? attr("ID") : raw.element;
    node.name = attr("name");
    node.parent = raw.parent;
    if (node.subtree) {
      node.path = attr("_fullpath");
      subtree_by_path[node.path] = static_cast<int>(i);
    } else {
      const std::string own = node.name.empty() || node.name == node.id ? node.id + "::" + uid : node.name;
      node.path = raw.instance.empty() ? own : raw.instance + "/" + own;
    }
    if (tree.by_uid.size() <= node.uid) tree.by_uid.resize(node.uid + 1u, -1);
    if (tree.by_uid[node.uid] != -1) return Status::corruption("tree XML: _uid " + uid + " used twice");
    tree.by_uid[node.uid] = static_cast<int>(i);
  }
  // The root of each SubTree instance is the child of the SubTree node of the same _fullpath; the
  // first <BehaviorTree> is the main tree (WriteTreeToXML writes tree.subtrees in order).
  for (std::size_t k = 0; k < state.instance_roots.size(); ++k) {
    const auto& [path, first] = state.instance_roots[k];
    const int end = k + 1 < state.instance_roots.size() ? state.instance_roots[k + 1].second
                                                        : static_cast<int>(state.nodes.size());
    if (first >= end) continue;  // an empty <BehaviorTree>
    if (k == 0) {
      tree.root = first;
      continue;
    }
    auto it = subtree_by_path.find(path);
    if (it != subtree_by_path.end()) tree.nodes[static_cast<std::size_t>(first)].parent = it->second;
  }

  // Port values: input ports by the model (all non-reserved attributes for IDs it does not list and
  // for SubTrees, whose attributes are the remapping), references resolved through SubTree remapping.
  std::function<void(std::size_t)> resolve;
  std::vector<char> done(state.nodes.size(), 0);
  resolve = [&](std::size_t i) {
    if (done[i]) return;
    done[i] = 1;
    const RawNode& raw = state.nodes[i];
    TreeNode& node = tree.nodes[i];
    auto model = state.input_ports.find(node.id);
    const bool filter = !node.subtree && model != state.input_ports.end();
    auto scope = subtree_by_path.find(raw.instance);
    const int outer = raw.instance.empty() || scope == subtree_by_path.end() ? -1 : scope->second;
    if (outer >= 0) resolve(static_cast<std::size_t>(outer));
    for (const auto& [name, value] : raw.attributes) {
      if (reserved_attribute(name)) continue;
      if (filter && model->second.count(name) == 0) continue;
      PortValue port{name, value, false};
      std::string key;
      if (reference_key(value, name, key)) {
        port.unresolved = true;
        if (outer >= 0) {
          // A key the SubTree does not remap is an entry of the instance's own blackboard (or, with
          // _autoremap, of the outer one), written at run time: the XML does not determine it.
          const TreeNode& s = tree.nodes[static_cast<std::size_t>(outer)];
          for (const PortValue& remap : s.ports) {
            if (remap.name != key) continue;
            port.value = remap.value;
            port.unresolved = remap.unresolved;
            break;
          }
        }
      }
      node.ports.push_back(std::move(port));
    }
  };
  for (std::size_t i = 0; i < state.nodes.size(); ++i) resolve(i);
  return tree;
}

Result<std::shared_ptr<const Tree>> shared_tree_xml(std::string_view xml) {
  // Parsing is most of what reading a small run costs; a few entries cover a directory that mixes
  // the trees of a few applications, and bound what the cache holds.
  constexpr std::size_t kCachedTrees = 4;
  struct Entry {
    std::string xml;
    std::shared_ptr<const Tree> tree;
  };
  static std::mutex mutex;
  static std::vector<Entry> cache;  // most recently used first
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (std::size_t i = 0; i < cache.size(); ++i) {
      if (cache[i].xml != xml) continue;
      std::rotate(cache.begin(), cache.begin() + static_cast<std::ptrdiff_t>(i),
                  cache.begin() + static_cast<std::ptrdiff_t>(i) + 1);
      return cache.front().tree;
    }
  }
  Result<Tree> parsed = parse_tree_xml(xml);
  if (!parsed) return parsed.status();
  auto tree = std::make_shared<const Tree>(std::move(parsed).value());
  std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() == kCachedTrees) cache.pop_back();
  cache.insert(cache.begin(), Entry{std::string(xml), tree});
  return std::shared_ptr<const Tree>(tree);
}

}  // namespace cramq::btcpp

// The tree XML that both BehaviorTree.CPP loggers store (WriteTreeToXML(tree, true, true)): every node
// with its `_uid`, each SubTree instance as a <BehaviorTree> with the SubTree's `_fullpath`, and the
// TreeNodesModel that says which attributes are input ports. Internal to src/btcpp.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "cramq/core/status.h"

namespace cramq::btcpp {

struct PortValue {
  std::string name;
  std::string value;        // the literal, or the reference as written ("{second}") when unresolved
  bool unresolved = false;  // a blackboard reference the XML does not determine
};

struct TreeNode {
  std::uint16_t uid = 0;
  std::string id;        // registration ID: the element name, or its ID attribute (SubTree, Action ID=)
  std::string name;      // the name attribute ("" when none)
  std::string path;      // BehaviorTree.CPP's fullPath(): "transport_cup/GoTo::7/NavigateTo::11"
  int parent = -1;       // index in Tree::nodes; -1 for the root
  bool subtree = false;  // a SubTree node (its child is the root of the instance's <BehaviorTree>)
  std::vector<PortValue> ports;  // input ports from the XML, references resolved where possible
};

struct Tree {
  std::vector<TreeNode> nodes;  // in document order; nodes[root] is the main tree's root
  int root = -1;
  std::vector<int> by_uid;  // uid -> index in nodes, -1 when no node has that uid
  int index(std::uint16_t uid) const { return uid < by_uid.size() ? by_uid[uid] : -1; }
};

// Errors: Corruption "tree XML: LINE:COL: what" for XML that does not parse or has no main tree.
Result<Tree> parse_tree_xml(std::string_view xml);

// parse_tree_xml through a process-wide cache of the last few distinct texts (compared whole): the
// runs of one application carry the same tree, which a directory import then parses once. Errors are
// not cached. Thread-safe; the tree is immutable and stays valid while the pointer is held.
Result<std::shared_ptr<const Tree>> shared_tree_xml(std::string_view xml);

}  // namespace cramq::btcpp

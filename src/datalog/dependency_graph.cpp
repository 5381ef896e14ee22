#include "dependency_graph.h"

#include <algorithm>
#include <unordered_map>

namespace cramq::datalog {

std::vector<std::vector<std::string>> strongly_connected_components(
    const std::vector<std::string>& roots,
    const std::map<std::string, std::vector<std::string>>& successors) {
  static const std::vector<std::string> kNone;
  struct NodeState {
    int index = -1;
    int low = 0;
    bool on_stack = false;
  };
  std::unordered_map<std::string, NodeState> state;
  std::vector<std::string> stack;
  std::vector<std::vector<std::string>> components;
  int counter = 0;
  // The explicit call stack: a node and how many of its successors it has visited.
  struct Frame {
    const std::string* node;
    const std::vector<std::string>* next;
    std::size_t done;
  };
  auto successors_of = [&](const std::string& v) -> const std::vector<std::string>& {
    auto it = successors.find(v);
    return it == successors.end() ? kNone : it->second;
  };
  for (const std::string& root : roots) {
    if (state[root].index >= 0) continue;
    std::vector<Frame> calls;
    auto enter = [&](const std::string& v) {
      NodeState& s = state[v];
      s.index = s.low = counter++;
      s.on_stack = true;
      stack.push_back(v);
      calls.push_back(Frame{&v, &successors_of(v), 0});
    };
    enter(root);
    while (!calls.empty()) {
      Frame& f = calls.back();
      if (f.done < f.next->size()) {
        const std::string& w = (*f.next)[f.done++];
        NodeState& ws = state[w];
        if (ws.index < 0) {
          enter(w);
        } else if (ws.on_stack) {
          NodeState& vs = state[*f.node];
          vs.low = std::min(vs.low, ws.index);
        }
        continue;
      }
      const std::string& v = *f.node;
      calls.pop_back();
      NodeState& vs = state[v];
      if (!calls.empty()) {
        NodeState& parent = state[*calls.back().node];
        parent.low = std::min(parent.low, vs.low);
      }
      if (vs.low != vs.index) continue;
      std::vector<std::string> component;
      while (true) {
        std::string w = std::move(stack.back());
        stack.pop_back();
        state[w].on_stack = false;
        const bool last = w == v;
        component.push_back(std::move(w));
        if (last) break;
      }
      components.push_back(std::move(component));
    }
  }
  return components;
}

}  // namespace cramq::datalog

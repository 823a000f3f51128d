#include "walk/dynamics/rerooted_tree.hpp"

#include <stdexcept>
#include <string>

namespace walk {

ReRootedTree reRootTree(const Model& model, int base_body) {
  const int n = static_cast<int>(model.bodies.size());
  if (base_body < 0 || base_body >= n)
    throw std::invalid_argument("reRootTree: base body index " + std::to_string(base_body) + " is outside [0, " +
                                std::to_string(n) + ") for model '" + model.name + "'");
  // Undirected adjacency: children in index order, then the parent.
  std::vector<std::vector<int>> neighbours(n);
  for (int b = 1; b < n; ++b) neighbours[model.bodies[b].parent].push_back(b);
  for (int b = 1; b < n; ++b) neighbours[b].push_back(model.bodies[b].parent);

  ReRootedTree t;
  t.base_body = base_body;
  t.body.reserve(n);
  t.parent_slot.reserve(n);
  t.joint_body.reserve(n);
  t.sign.reserve(n);
  t.slot_of_body.assign(n, -1);

  // Depth-first preorder from the base (explicit stack of (body, parent slot)).
  std::vector<std::pair<int, int>> stack{{base_body, -1}};
  while (!stack.empty()) {
    const auto [b, parent_slot] = stack.back();
    stack.pop_back();
    const int slot = static_cast<int>(t.body.size());
    t.slot_of_body[b] = slot;
    t.body.push_back(b);
    t.parent_slot.push_back(parent_slot);
    if (parent_slot < 0) {
      t.joint_body.push_back(-1);
      t.sign.push_back(0.0);
    } else {
      const int p = t.body[parent_slot];
      if (model.bodies[b].parent == p) {  // forward: b is the joint's child
        t.joint_body.push_back(b);
        t.sign.push_back(1.0);
      } else {                            // reversed: b is the parent of the joint of p
        t.joint_body.push_back(p);
        t.sign.push_back(-1.0);
      }
    }
    // Push the unvisited neighbours (all but the new parent) in reverse, so the first is visited first.
    for (auto it = neighbours[b].rbegin(); it != neighbours[b].rend(); ++it)
      if (t.slot_of_body[*it] < 0) stack.push_back({*it, slot});
  }
  return t;
}

}  // namespace walk

// Internal: thread-confined node operations on an OctoMap OcTree.
//
// OcTreeBaseImpl's createNodeChild / expandNode / pruneNode all bump the tree-wide `tree_size`
// counter, so two threads may not call them even on disjoint subtrees. These replacements do the
// same allocation work (same new / new[] / delete / delete[] pairing as OctoMap, so OctoMap frees
// the nodes later) but count into a caller-owned delta that is added to `tree_size` once, on one
// thread, afterwards. The protected members are reached through pointers to member named via a
// derived class, which the language allows; no layout is assumed.
#pragma once

#include <octomap/OcTree.h>

#include <cstddef>

namespace swap::map::detail {

using TreeBase = octomap::OcTreeBaseImpl<octomap::OcTreeNode, octomap::AbstractOccupancyOcTree>;

struct TreeAccess : octomap::OcTree {
  static size_t TreeBase::*treeSize() { return &TreeAccess::tree_size; }
  static bool TreeBase::*sizeChanged() { return &TreeAccess::size_changed; }
};

struct NodeAccess : octomap::OcTreeNode {
  static octomap::AbstractOcTreeNode** octomap::OcTreeDataNode<float>::*childrenMember() { return &NodeAccess::children; }
};

inline octomap::AbstractOcTreeNode**& childrenOf(octomap::OcTreeNode* node) { return node->*NodeAccess::childrenMember(); }

/// As OcTreeBaseImpl::createNodeChild, counting into node_delta.
inline octomap::OcTreeNode* createChild(octomap::OcTreeNode* node, unsigned pos, long& node_delta) {
  octomap::AbstractOcTreeNode**& children = childrenOf(node);
  if (children == nullptr) {
    children = new octomap::AbstractOcTreeNode*[8];
    for (unsigned i = 0; i < 8; ++i) children[i] = nullptr;
  }
  auto* child = new octomap::OcTreeNode();
  children[pos] = child;
  ++node_delta;
  return child;
}

/// As OcTreeBaseImpl::expandNode (children take the node's value).
inline void expand(octomap::OcTreeNode* node, long& node_delta) {
  for (unsigned i = 0; i < 8; ++i) createChild(node, i, node_delta)->copyData(*node);
}

/// As OcTreeBaseImpl::pruneNode: collapses 8 equal leaf children into the node.
inline bool prune(const octomap::OcTree& tree, octomap::OcTreeNode* node, long& node_delta) {
  if (!tree.isNodeCollapsible(node)) return false;
  octomap::AbstractOcTreeNode**& children = childrenOf(node);
  node->copyData(*static_cast<octomap::OcTreeNode*>(children[0]));
  for (unsigned i = 0; i < 8; ++i) {
    delete static_cast<octomap::OcTreeNode*>(children[i]);
    children[i] = nullptr;
  }
  delete[] children;
  children = nullptr;
  node_delta -= 8;
  return true;
}

/// Frees the (all-null) children array of a node whose last child was deleted; OctoMap 1.9.7's
/// deleteNode leaves it behind and then asserts on it in the node's destructor.
inline void freeEmptyChildArray(octomap::OcTreeNode* node) {
  octomap::AbstractOcTreeNode**& children = childrenOf(node);
  delete[] children;
  children = nullptr;
}

/// Adds a node-count delta gathered by the helpers above (call on one thread).
inline void commitNodeDelta(octomap::OcTree& tree, long node_delta) {
  if (node_delta == 0) return;
  TreeBase& base = tree;
  base.*TreeAccess::treeSize() = size_t(long(base.*TreeAccess::treeSize()) + node_delta);
  base.*TreeAccess::sizeChanged() = true;
}

}  // namespace swap::map::detail

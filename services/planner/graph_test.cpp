#include "planner/graph.hpp"

#include <gtest/gtest.h>

namespace swap::planner {
namespace {

using core::Vec3;

TEST(Dijkstra, ShortestPathAroundALongEdge) {
  Graph g;
  const int a = g.addVertex(Vec3(0, 0, 0)), b = g.addVertex(Vec3(1, 0, 0)), c = g.addVertex(Vec3(2, 0, 0)),
            d = g.addVertex(Vec3(1, 5, 0)), isolated = g.addVertex(Vec3(9, 9, 9));
  g.addEdge(a, b);
  g.addEdge(b, c);
  g.addEdge(a, d);
  g.addEdge(d, c);
  const auto sp = dijkstra(g, a);
  EXPECT_DOUBLE_EQ(sp.distance[c], 2.0);
  EXPECT_EQ(sp.pathTo(c), (std::vector<int>{a, b, c}));
  EXPECT_FALSE(sp.reachable(isolated));
  EXPECT_TRUE(sp.pathTo(isolated).empty());
  EXPECT_EQ(sp.pathTo(a), std::vector<int>{a});
}

TEST(Graph, NearAndNearest) {
  Graph g;
  g.addVertex(Vec3(0, 0, 0));
  g.addVertex(Vec3(3, 0, 0));
  g.addVertex(Vec3(1, 0, 0));
  EXPECT_EQ(g.near(Vec3(0.1, 0, 0), 1.5), (std::vector<int>{0, 2}));
  EXPECT_EQ(g.nearest(Vec3(2.6, 0, 0)), 1);
  EXPECT_EQ(Graph().nearest(Vec3(0, 0, 0)), -1);
  EXPECT_TRUE(dijkstra(Graph(), 0).distance.empty());
}

}  // namespace
}  // namespace swap::planner

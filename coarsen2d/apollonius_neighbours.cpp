#include "coarsen2d/apollonius_neighbours.hpp"

#include <CGAL/Apollonius_graph_2.h>
#include <CGAL/Apollonius_graph_filtered_traits_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <functional>
#include <unordered_map>
#include <utility>

namespace nvs::coarsen2d {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Traits = CGAL::Apollonius_graph_filtered_traits_2<Kernel>;
using Graph = CGAL::Apollonius_graph_2<Traits>;

// Apexes are distinct (validate_cones), so a site's position names it.
struct PositionHash {
  std::size_t operator()(const std::pair<double, double>& p) const noexcept {
    const std::size_t a = std::hash<double>{}(p.first), b = std::hash<double>{}(p.second);
    return a ^ (b + 0x9e3779b97f4a7c15ULL + (a << 6) + (a >> 2));
  }
};

// Below this many visible sites CGAL's graph has dimension < 2; every pair is then a candidate.
constexpr std::size_t all_pairs_limit = 3;

}  // namespace

NeighbourGraph apollonius_neighbours(const std::vector<WeightedSite>& sites) {
  const std::size_t n = sites.size();
  NeighbourGraph result;
  result.neighbours.assign(n, {});
  result.hidden.assign(n, true);
  Graph graph;
  std::unordered_map<std::pair<double, double>, int, PositionHash> index_of;
  index_of.reserve(n);
  // Inserted along a space-filling curve, each next to the last: CGAL's search for the site's
  // place then starts beside it.
  std::vector<Kernel::Point_2> points;
  points.reserve(n);
  for (const WeightedSite& site : sites) points.emplace_back(site.x, site.y);
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  const auto point_of = CGAL::make_property_map(points);
  CGAL::spatial_sort(order.begin(), order.end(), CGAL::Spatial_sort_traits_adapter_2<Kernel, decltype(point_of)>(point_of));
  Graph::Vertex_handle near;
  for (const std::size_t i : order) {
    const Graph::Vertex_handle v = graph.insert(Traits::Site_2(points[i], sites[i].weight), near);
    if (v != Graph::Vertex_handle()) near = v;
    index_of.emplace(std::pair{sites[i].x, sites[i].y}, static_cast<int>(i));
  }
  std::vector<int> visible;
  for (auto v = graph.finite_vertices_begin(); v != graph.finite_vertices_end(); ++v) {
    const auto& p = v->site().point();
    const int i = index_of.at({p.x(), p.y()});
    result.hidden[static_cast<std::size_t>(i)] = false;
    visible.push_back(i);
  }
  if (graph.dimension() < 2 || visible.size() <= all_pairs_limit) {
    for (int i : visible) {
      for (int j : visible) {
        if (i != j) result.neighbours[static_cast<std::size_t>(i)].push_back(j);
      }
    }
    return result;
  }
  for (auto v = graph.finite_vertices_begin(); v != graph.finite_vertices_end(); ++v) {
    const auto& p = v->site().point();
    auto& list = result.neighbours[static_cast<std::size_t>(index_of.at({p.x(), p.y()}))];
    auto circulator = graph.incident_vertices(v), done = circulator;
    do {
      if (!graph.is_infinite(circulator)) {
        const auto& q = circulator->site().point();
        list.push_back(index_of.at({q.x(), q.y()}));
      }
    } while (++circulator != done);
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return result;
}

}  // namespace nvs::coarsen2d

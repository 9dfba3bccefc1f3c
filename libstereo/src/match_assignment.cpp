// The optimal one-to-one assignment of the candidates' total penalty, with a gate for "no match".
//
// Leaving a segment unmatched costs g / 2 (g = no_match_gate), so a matching M costs
//   g (S + T) / 2 + sum_{(s,t) in M} (P(s, t) - g),
// and the problem is a rectangular assignment of every left segment either to a right segment
// (cost c = P - g, kept only where it is < 0) or to a private dummy (cost 0). It is solved by
// successive shortest augmenting paths with potentials u (left) and v (right), the core of the
// Hungarian and Jonker-Volgenant methods: reduced costs c - u_s - v_t stay >= 0 and are 0 on
// matched pairs; each left segment in turn is joined by a Dijkstra search over the sparse
// candidate edges and the matched pairs, then the potentials of the searched nodes move by
// their distance below the path's length d*, u_s += d* - d(s), v_t += d(t) - d* (Johnson's
// reweighting), which keeps every reduced cost >= 0 and makes the path tight. A search never
// leaves the connected component of the candidate graph it starts in, so each component is
// solved on its own, at the cost of its own edges only; union-find counts the components.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

#include "match_internal.hpp"

namespace stereo::match_internal {
namespace {

struct Edge {
  int right = 0;  // right segment, or T + s for the dummy of left segment s
  double cost = 0.0;
};

int Find(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

}  // namespace

std::vector<SegmentPair> AssignByComponents(std::span<const SegmentPair> candidates,
                                            double no_match_gate, int* components) {
  HMI_CHECK(std::isfinite(no_match_gate) && no_match_gate > 0.0);
  int S = 0, T = 0;
  for (const SegmentPair& c : candidates) {
    HMI_CHECK(c.left >= 0 && c.right >= 0 && std::isfinite(c.penalty));
    S = std::max(S, c.left + 1);
    T = std::max(T, c.right + 1);
  }

  // Edges worth taking (P < g), per left segment, plus each left segment's dummy.
  std::vector<int> offset(S + 1, 0);
  for (const SegmentPair& c : candidates) {
    if (c.penalty < no_match_gate) ++offset[c.left + 1];
  }
  for (int s = 0; s < S; ++s) offset[s + 1] += offset[s] + 1;
  std::vector<Edge> edges(offset[S]);
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  std::vector<int> pair_of_edge(offset[S], -1);
  std::vector<int> parent(S + T);
  std::iota(parent.begin(), parent.end(), 0);
  for (int k = 0; k < static_cast<int>(candidates.size()); ++k) {
    const SegmentPair& c = candidates[k];
    if (!(c.penalty < no_match_gate)) continue;
    pair_of_edge[fill[c.left]] = k;
    edges[fill[c.left]++] = {c.right, c.penalty - no_match_gate};
    parent[Find(parent, c.left)] = Find(parent, S + c.right);
  }
  for (int s = 0; s < S; ++s) edges[fill[s]] = {T + s, 0.0};
  if (components) {
    int count = 0;
    std::vector<char> has_edge(S + T, 0);
    for (const SegmentPair& c : candidates) {
      if (c.penalty < no_match_gate) has_edge[c.left] = has_edge[S + c.right] = 1;
    }
    for (int x = 0; x < S + T; ++x) count += has_edge[x] && Find(parent, x) == x;
    *components = count;
  }

  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int nodes = T + S;  // right segments, then one dummy per left segment
  std::vector<double> u(S), v(nodes, 0.0);
  for (int s = 0; s < S; ++s) {
    u[s] = 0.0;  // the dummy's cost; every real edge kept is below it
    for (int e = offset[s]; e < offset[s + 1]; ++e) u[s] = std::min(u[s], edges[e].cost);
  }
  std::vector<int> match_of_right(nodes, -1);  // left segment on each right node
  std::vector<int> edge_of_left(S, -1);        // edge each left segment is matched by
  std::vector<double> dist(nodes, kInf);
  std::vector<int> via(nodes, -1);  // edge that reached each right node
  std::vector<char> done(nodes, 0);
  std::vector<int> touched, finished;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;

  for (int source = 0; source < S; ++source) {
    if (offset[source + 1] - offset[source] == 1) continue;  // only the dummy: stays unmatched
    auto relax = [&](int s, double base) {
      for (int e = offset[s]; e < offset[s + 1]; ++e) {
        const int t = edges[e].right;
        if (done[t]) continue;  // settled: rounding must not rewire the search tree
        const double d = base + edges[e].cost - u[s] - v[t];
        if (d < dist[t]) {
          if (dist[t] == kInf) touched.push_back(t);
          dist[t] = d;
          via[t] = e;
          heap.push({d, t});
        }
      }
    };
    relax(source, 0.0);
    int sink = -1;
    while (!heap.empty()) {
      const auto [d, t] = heap.top();
      heap.pop();
      if (done[t] || d > dist[t]) continue;
      done[t] = 1;
      finished.push_back(t);
      if (match_of_right[t] < 0) {
        sink = t;
        break;
      }
      relax(match_of_right[t], d);
    }
    HMI_CHECK(sink >= 0);  // the source's own dummy is always free
    const double length = dist[sink];
    // Johnson's reweighting over the searched nodes; a left node's distance is that of the
    // right node it is matched to (the source's is 0).
    u[source] += length;
    for (const int t : finished) {
      if (t == sink) continue;
      u[match_of_right[t]] += length - dist[t];
      v[t] += dist[t] - length;
    }
    // Augment along the path back to the source.
    for (int t = sink;;) {
      const int e = via[t];
      const int s =
          static_cast<int>(std::upper_bound(offset.begin(), offset.end(), e) - offset.begin()) - 1;
      const int previous = edge_of_left[s] >= 0 ? edges[edge_of_left[s]].right : -1;
      match_of_right[t] = s;
      edge_of_left[s] = e;
      if (s == source) break;
      t = previous;
    }
    for (const int t : touched) dist[t] = kInf, done[t] = 0;
    touched.clear();
    finished.clear();
    while (!heap.empty()) heap.pop();
  }

  std::vector<SegmentPair> pairs;
  for (int s = 0; s < S; ++s) {
    if (edge_of_left[s] >= 0 && pair_of_edge[edge_of_left[s]] >= 0) {
      pairs.push_back(candidates[pair_of_edge[edge_of_left[s]]]);
    }
  }
  return SortedByLeft(std::move(pairs));
}

}  // namespace stereo::match_internal

namespace stereo {

std::vector<SegmentPair> OptimalAssignment(std::span<const SegmentPair> candidates,
                                           double no_match_gate) {
  return match_internal::AssignByComponents(candidates, no_match_gate, nullptr);
}

}  // namespace stereo

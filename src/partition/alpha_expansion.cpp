// Alpha-expansion with Potts smoothness and label costs on Boykov-Kolmogorov max-flow.
//
// libmaxflow (Debian's libmaxflow-dev) ships the template sources; the shared library only holds
// the <int,int,int>, <short,int,int>, <float,...> and <double,...> instances. This is the one
// translation unit that includes graph.cpp (MAXFLOW_INCLUDE_TEMPLATE_IMPLEMENTATION), so that
// any capacity type can be used and the solver's hot calls inline.
//
// One expansion move on label a (binary variable x_p per node: 0 = keep f_p, 1 = take a; source
// side = 0, sink side = 1):
//  - only nodes that allow a and do not already have it take part; every other node is fixed and
//    its edges to participants become unary terms;
//  - data: D_p(f_p) on x_p = 0, D_p(a) on x_p = 1;
//  - Potts edge (p,q) between participants: f_p == f_q gives w [x_p != x_q]; f_p != f_q gives
//    E(0,0) = E(0,1) = E(1,0) = w, E(1,1) = 0, built as w on x_q = 0 plus an arc p->q of w
//    (Kolmogorov-Zabih 2004), i.e. w (1 - x_p x_q);
//  - label costs (Delong et al. 2012): a label l != a whose every node takes part gets an
//    auxiliary node y (y = 1 "l survives"): h_l on y = 0, and h_l on (x_p = 0, y = 1) for each
//    of its nodes, which is min over y of h_l [some node keeps l]. If a is unused, h_a [some
//    x_p = 1] is left out of the graph: it is the same for every non-empty move, so the cut
//    without it is the optimal move whenever a move gains, and the energy check (which counts h_a)
//    rejects it otherwise. (An auxiliary node z tied to every participant, as in Delong et al.,
//    gives the same optimum but is a hub: on the graph-cut bench with label costs its 32 moves
//    took three quarters of all max-flow time.)
//    A label some of whose nodes cannot take a is a constant of the move.
// Every term is submodular, so the min cut is the optimal move. Its energy change is then
// recomputed in double from the problem itself and the move is only kept if it lowers the energy.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "zomefab/graph_cut.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wsign-compare"
#define MAXFLOW_INCLUDE_TEMPLATE_IMPLEMENTATION
#include <maxflow.h>
#undef TERMINAL
#undef ORPHAN
#pragma GCC diagnostic pop
// graph.cpp's reallocate_* rebase pointers from the old block after realloc (GCC 12 flags it where
// the templates are instantiated, at the end of this file). The solver sizes the graph for its
// largest move up front, so no reallocation happens.
#pragma GCC diagnostic ignored "-Wuse-after-free"

namespace zomefab {

namespace {
// libmaxflow's error callback (an allocation failed), as an exception alpha_expansion turns into an error.
struct MaxflowFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};
[[noreturn]] void maxflow_failed(const char* message) { throw MaxflowFailed(message ? message : "allocation failed"); }
}  // namespace
namespace {

Error invalid(const std::string& m) { return make_error(ErrorCode::kInvalidArgument, "graph cut: " + m); }

Status validate(const LabelingProblem& pb) {
  if (pb.nodes < 0 || pb.labels < 0) return invalid("negative node or label count");
  if (static_cast<int64_t>(pb.data.size()) != pb.nodes)
    return invalid("data has " + std::to_string(pb.data.size()) + " entries for " + std::to_string(pb.nodes) + " nodes");
  std::vector<int> seen(static_cast<size_t>(pb.labels), -1);
  for (int p = 0; p < pb.nodes; ++p) {
    if (pb.data[p].empty()) return invalid("node " + std::to_string(p) + " has no allowed label");
    for (auto [l, c] : pb.data[p]) {
      if (l < 0 || l >= pb.labels)
        return invalid("node " + std::to_string(p) + ": label " + std::to_string(l) + " out of range 0.." +
                       std::to_string(pb.labels - 1));
      if (seen[l] == p) return invalid("node " + std::to_string(p) + ": label " + std::to_string(l) + " listed twice");
      seen[l] = p;
      if (!std::isfinite(c)) return invalid("node " + std::to_string(p) + ": non-finite cost for label " + std::to_string(l));
    }
  }
  if (pb.edge_weight.size() != pb.edges.size())
    return invalid(std::to_string(pb.edge_weight.size()) + " edge weights for " + std::to_string(pb.edges.size()) + " edges");
  for (size_t e = 0; e < pb.edges.size(); ++e) {
    for (int v : pb.edges[e])
      if (v < 0 || v >= pb.nodes) return invalid("edge " + std::to_string(e) + ": node " + std::to_string(v) + " out of range");
    double w = pb.edge_weight[e];
    if (!std::isfinite(w) || w < 0) return invalid("edge " + std::to_string(e) + ": weight must be finite and >= 0");
  }
  if (!pb.label_cost.empty()) {
    if (static_cast<int64_t>(pb.label_cost.size()) != pb.labels)
      return invalid(std::to_string(pb.label_cost.size()) + " label costs for " + std::to_string(pb.labels) + " labels");
    for (int l = 0; l < pb.labels; ++l)
      if (!std::isfinite(pb.label_cost[l]) || pb.label_cost[l] < 0)
        return invalid("label cost " + std::to_string(l) + " must be finite and >= 0");
  }
  return {};
}

// Cost of label l at node p, or +inf when not allowed.
double data_cost(const LabelingProblem& pb, int p, int l) {
  for (auto [m, c] : pb.data[p])
    if (m == l) return c;
  return std::numeric_limits<double>::infinity();
}

struct Energy {
  double data = 0, smooth = 0, label = 0;
  double total() const { return data + smooth + label; }
};

// Precondition: pb valid, label.size() == nodes, labels in range.
Energy energy_of(const LabelingProblem& pb, const std::vector<int>& label) {
  Energy e;
  for (int p = 0; p < pb.nodes; ++p) e.data += data_cost(pb, p, label[p]);
  for (size_t i = 0; i < pb.edges.size(); ++i)
    if (label[pb.edges[i][0]] != label[pb.edges[i][1]]) e.smooth += pb.edge_weight[i];
  if (!pb.label_cost.empty()) {
    std::vector<char> used(static_cast<size_t>(pb.labels), 0);
    for (int l : label) used[l] = 1;
    for (int l = 0; l < pb.labels; ++l)
      if (used[l]) e.label += pb.label_cost[l];
  }
  return e;
}

// The problem in compressed form plus the current labeling.
class Solver {
 public:
  Solver(const LabelingProblem& pb, std::vector<int> initial) : pb_(pb), n_(pb.nodes), k_(pb.labels) {
    // Per label: the nodes allowing it and their cost (in node order).
    lab_off_.assign(k_ + 1, 0);
    node_off_.assign(n_ + 1, 0);
    for (int p = 0; p < n_; ++p) {
      node_off_[p + 1] = node_off_[p] + static_cast<int>(pb.data[p].size());
      for (auto [l, c] : pb.data[p]) ++lab_off_[l + 1];
    }
    for (int l = 0; l < k_; ++l) lab_off_[l + 1] += lab_off_[l];
    lab_node_.resize(lab_off_[k_]);
    lab_cost_.resize(lab_off_[k_]);
    node_label_.resize(node_off_[n_]);
    {
      std::vector<int> fill(lab_off_.begin(), lab_off_.end() - 1);
      for (int p = 0; p < n_; ++p) {
        int j = node_off_[p];
        for (auto [l, c] : pb.data[p]) {
          lab_node_[fill[l]] = p;
          lab_cost_[fill[l]++] = c;
          node_label_[j++] = l;
        }
      }
    }
    // Adjacency without self-loops and zero weights.
    adj_off_.assign(n_ + 1, 0);
    for (size_t e = 0; e < pb.edges.size(); ++e) {
      auto [a, b] = pb.edges[e];
      if (a == b || pb.edge_weight[e] == 0) continue;
      ++adj_off_[a + 1];
      ++adj_off_[b + 1];
    }
    for (int p = 0; p < n_; ++p) adj_off_[p + 1] += adj_off_[p];
    adj_node_.resize(adj_off_[n_]);
    adj_w_.resize(adj_off_[n_]);
    {
      std::vector<int> fill(adj_off_.begin(), adj_off_.end() - 1);
      for (size_t e = 0; e < pb.edges.size(); ++e) {
        auto [a, b] = pb.edges[e];
        double w = pb.edge_weight[e];
        if (a == b || w == 0) continue;
        adj_node_[fill[a]] = b;
        adj_w_[fill[a]++] = w;
        adj_node_[fill[b]] = a;
        adj_w_[fill[b]++] = w;
      }
    }
    has_label_cost_ = false;
    h_.assign(k_, 0.0);
    if (!pb.label_cost.empty()) {
      h_ = pb.label_cost;
      has_label_cost_ = std::any_of(h_.begin(), h_.end(), [](double v) { return v > 0; });
    }

    label_ = std::move(initial);
    cur_cost_.resize(n_);
    count_.assign(k_, 0);
    for (int p = 0; p < n_; ++p) {
      cur_cost_[p] = data_cost(pb, p, label_[p]);
      ++count_[label_[p]];
    }
    if (has_label_cost_) {
      // Per label, its nodes (a doubly linked list), for mark_dirty.
      mem_head_.assign(k_, -1);
      mem_next_.assign(n_, -1);
      mem_prev_.assign(n_, -1);
      for (int p = n_ - 1; p >= 0; --p) link(p, label_[p]);
      seen_.assign(k_, 0);
    }
    energy_ = energy_of(pb, label_).total();

    local_.assign(n_, -1);
    moving_.assign(n_, 0);
    cnt_in_.assign(k_, 0);
    aux_.assign(k_, -1);
    dirty_.assign(k_, 1);
    // Largest move graph: every node allowing the label, each with its arcs and two auxiliary arcs.
    for (int l = 0; l < k_; ++l) {
      int64_t nodes = lab_off_[l + 1] - lab_off_[l], arcs = 2 * nodes;
      for (int i = lab_off_[l]; i < lab_off_[l + 1]; ++i) {
        int p = lab_node_[i];
        arcs += adj_off_[p + 1] - adj_off_[p];
      }
      max_nodes_ = std::max<int64_t>(max_nodes_, nodes + k_ + 1);
      max_arcs_ = std::max<int64_t>(max_arcs_, arcs);
    }
  }

  double energy() const { return energy_; }
  const std::vector<int>& label() const { return label_; }

  // Runs cycles; returns (cycles run, moves kept) and fills the per-cycle energies.
  template <class Cap>
  void run(int max_cycles, double scale, unsigned long long order_seed, LabelingResult& out) {
    using G = maxflow::Graph<Cap, Cap, Cap>;
    // Without an error function libmaxflow prints and calls exit(1) when an allocation fails
    // (exit 1 means "validate found problems"); this one throws, and alpha_expansion reports it.
    G g(static_cast<int>(std::min<int64_t>(max_nodes_, 1 << 30)), static_cast<int>(std::min<int64_t>(max_arcs_, 1 << 29)), &maxflow_failed);
    out.cycle_energy.push_back(energy_);
    std::vector<int> order(static_cast<size_t>(k_));
    for (int a = 0; a < k_; ++a) order[static_cast<size_t>(a)] = a;
    std::mt19937_64 rng(order_seed);
    for (int cycle = 0; cycle < max_cycles; ++cycle) {
      bool improved = false;
      if (order_seed != 0)
        for (int i = k_ - 1; i > 0; --i) {
          // Fisher-Yates with a draw of our own: std::uniform_int_distribution differs by library.
          const auto j = static_cast<int>(rng() % static_cast<unsigned long long>(i + 1));
          std::swap(order[static_cast<size_t>(i)], order[static_cast<size_t>(j)]);
        }
      for (int a : order) {
        if (!dirty_[a]) continue;
        if (expand<Cap>(g, a, scale)) {
          improved = true;
          ++out.moves;
        }
      }
      ++out.iterations;
      out.cycle_energy.push_back(energy_);
      if (!improved) break;
    }
    out.expansions = expansions_;
  }

 private:
  template <class Cap>
  static Cap cap(double v, double scale) {
    if constexpr (std::is_floating_point_v<Cap>) {
      (void)scale;
      return static_cast<Cap>(v);
    } else {
      return static_cast<Cap>(std::llround(v * scale));
    }
  }

  // One expansion move on label a; true if it was kept (the energy went down).
  template <class Cap>
  bool expand(maxflow::Graph<Cap, Cap, Cap>& g, int a, double scale) {
    using G = maxflow::Graph<Cap, Cap, Cap>;
    dirty_[a] = 0;
    part_.clear();
    alpha_cost_.clear();
    for (int i = lab_off_[a]; i < lab_off_[a + 1]; ++i) {
      int p = lab_node_[i];
      if (label_[p] == a) continue;
      local_[p] = static_cast<int>(part_.size());
      part_.push_back(p);
      alpha_cost_.push_back(lab_cost_[i]);
    }
    const int m = static_cast<int>(part_.size());
    if (m == 0) return false;

    g.reset();
    g.add_node(m);
    e0_.assign(m, 0.0);
    e1_.assign(m, 0.0);
    for (int i = 0; i < m; ++i) {
      const int p = part_[i], fp = label_[p];
      e0_[i] += cur_cost_[p];
      e1_[i] += alpha_cost_[i];
      for (int t = adj_off_[p]; t < adj_off_[p + 1]; ++t) {
        const int q = adj_node_[t], fq = label_[q];
        const double w = adj_w_[t];
        const int j = local_[q];
        if (j >= 0) {
          if (j < i) continue;  // each edge once
          if (fp == fq) {
            const Cap c = cap<Cap>(w, scale);
            g.add_edge(i, j, c, c);
          } else {
            e0_[j] += w;  // w (1 - x_p x_q) = w [x_q = 0] + w [x_p = 0, x_q = 1]
            g.add_edge(i, j, cap<Cap>(w, scale), Cap(0));
          }
        } else {
          if (fp != fq) e0_[i] += w;
          if (a != fq) e1_[i] += w;
        }
      }
    }
    for (int i = 0; i < m; ++i) {
      // add_tweights(i, source cap = cost of x = 1, sink cap = cost of x = 0), as a difference.
      const double d = e1_[i] - e0_[i];
      if (d > 0)
        g.add_tweights(i, cap<Cap>(d, scale), Cap(0));
      else if (d < 0)
        g.add_tweights(i, Cap(0), cap<Cap>(-d, scale));
    }
    if (has_label_cost_) {
      touched_.clear();
      for (int i = 0; i < m; ++i) {
        const int l = label_[part_[i]];
        if (cnt_in_[l]++ == 0) touched_.push_back(l);
      }
      for (int l : touched_) {
        if (h_[l] > 0 && cnt_in_[l] == count_[l]) {
          const int y = g.add_node();
          aux_[l] = y;
          g.add_tweights(y, Cap(0), cap<Cap>(h_[l], scale));
        }
      }
      for (int i = 0; i < m; ++i) {
        const int l = label_[part_[i]];
        if (aux_[l] >= 0) g.add_edge(i, aux_[l], cap<Cap>(h_[l], scale), Cap(0));
      }
      for (int l : touched_) {
        cnt_in_[l] = 0;
        aux_[l] = -1;
      }
    }
    ++expansions_;
    g.maxflow();

    changed_.clear();
    for (int i = 0; i < m; ++i)
      if (g.what_segment(i, G::SOURCE) == G::SINK) changed_.push_back(i);
    bool kept = false;
    if (!changed_.empty()) {
      // The move's real energy change, in double from the problem.
      for (int i : changed_) moving_[part_[i]] = 1;
      double delta = 0, mag = 0;
      for (int i : changed_) {
        const int p = part_[i], fp = label_[p];
        const double dd = alpha_cost_[i] - cur_cost_[p];
        delta += dd;
        mag += std::abs(alpha_cost_[i]) + std::abs(cur_cost_[p]);
        for (int t = adj_off_[p]; t < adj_off_[p + 1]; ++t) {
          const int q = adj_node_[t], fq = label_[q];
          const double w = adj_w_[t];
          double before, after;
          if (moving_[q]) {
            if (q < p) continue;
            before = fp != fq ? w : 0.0;
            after = 0.0;
          } else {
            before = fp != fq ? w : 0.0;
            after = a != fq ? w : 0.0;
          }
          delta += after - before;
          mag += w;
        }
      }
      if (has_label_cost_) {
        touched_.clear();
        for (int i : changed_) {
          const int l = label_[part_[i]];
          if (cnt_in_[l]++ == 0) touched_.push_back(l);
        }
        for (int l : touched_) {
          if (cnt_in_[l] == count_[l]) {
            delta -= h_[l];
            mag += h_[l];
          }
          cnt_in_[l] = 0;
        }
        if (count_[a] == 0) {
          delta += h_[a];
          mag += h_[a];
        }
      }
      kept = delta < -1e-12 * mag;
      if (kept) {
        for (int i : changed_) {
          const int p = part_[i];
          --count_[label_[p]];
          ++count_[a];
          if (has_label_cost_) {
            unlink(p);
            link(p, a);
          }
          label_[p] = a;
          cur_cost_[p] = alpha_cost_[i];
        }
        energy_ += delta;
        mark_dirty(a);  // touched_ still lists the labels that lost nodes
        dirty_[a] = 0;  // a second expansion on a right after an optimal one cannot gain
      }
      for (int i : changed_) moving_[part_[i]] = 0;
    }
    for (int p : part_) local_[p] = -1;
    return kept;
  }

  // After a kept move on a (applied, moving_ still set on the moved nodes): the labels whose move
  // graph it may have altered; any other label would solve again the graph it last solved without
  // gain. Data and Potts terms: the labels allowed at a moved node or at one of its neighbours.
  // Label costs: only a and the losers changed their node sets, so for a label b allowed at no
  // moved node the graph gains the auxiliary node of a loser l only if b is allowed at every node
  // l kept, and loses that of a only if b was allowed at every former node of a; whether h_b is
  // paid changes only if b lost all its nodes, which allow b (marked already).
  void mark_dirty(int a) {
    for (int i : changed_) {
      const int p = part_[i];
      for (int j = node_off_[p]; j < node_off_[p + 1]; ++j) dirty_[node_label_[j]] = 1;
      for (int t = adj_off_[p]; t < adj_off_[p + 1]; ++t) {
        const int q = adj_node_[t];
        for (int j = node_off_[q]; j < node_off_[q + 1]; ++j) dirty_[node_label_[j]] = 1;
      }
    }
    if (!has_label_cost_) return;
    if (h_[a] > 0) mark_common(a);
    for (int l : touched_)
      if (h_[l] > 0) mark_common(l);
  }

  // Marks the labels allowed at every node of l that is not moving. Only labels not dirty yet are
  // candidates, so the walk over l's nodes usually stops after a few nodes.
  void mark_common(int l) {
    cand_.clear();
    bool first = true;
    for (int p = mem_head_[l]; p >= 0; p = mem_next_[p]) {
      if (moving_[p]) continue;
      if (first) {
        for (int j = node_off_[p]; j < node_off_[p + 1]; ++j)
          if (!dirty_[node_label_[j]]) cand_.push_back(node_label_[j]);
        first = false;
      } else {
        for (int j = node_off_[p]; j < node_off_[p + 1]; ++j) seen_[node_label_[j]] = 1;
        cand_.erase(std::remove_if(cand_.begin(), cand_.end(), [&](int b) { return !seen_[b]; }), cand_.end());
        for (int j = node_off_[p]; j < node_off_[p + 1]; ++j) seen_[node_label_[j]] = 0;
      }
      if (cand_.empty()) return;
    }
    for (int b : cand_) dirty_[b] = 1;
  }

  void link(int p, int l) {
    mem_prev_[p] = -1;
    mem_next_[p] = mem_head_[l];
    if (mem_head_[l] >= 0) mem_prev_[mem_head_[l]] = p;
    mem_head_[l] = p;
  }
  // Precondition: p is in the list of label_[p].
  void unlink(int p) {
    if (mem_prev_[p] >= 0)
      mem_next_[mem_prev_[p]] = mem_next_[p];
    else
      mem_head_[label_[p]] = mem_next_[p];
    if (mem_next_[p] >= 0) mem_prev_[mem_next_[p]] = mem_prev_[p];
  }

  const LabelingProblem& pb_;
  int n_, k_;
  std::vector<int> lab_off_, lab_node_;
  std::vector<double> lab_cost_;
  std::vector<int> node_off_, node_label_;
  std::vector<int> adj_off_, adj_node_;
  std::vector<double> adj_w_;
  std::vector<double> h_;
  bool has_label_cost_ = false;
  int64_t max_nodes_ = 16, max_arcs_ = 16;

  std::vector<int> label_;
  std::vector<double> cur_cost_;
  std::vector<int> count_;
  std::vector<int> mem_head_, mem_next_, mem_prev_;  // per label its nodes (with label costs only)
  double energy_ = 0;
  int expansions_ = 0;

  // Scratch.
  std::vector<int> local_, part_, changed_, touched_, cnt_in_, aux_, cand_;
  std::vector<char> moving_, dirty_, seen_;
  std::vector<double> alpha_cost_, e0_, e1_;
};

}  // namespace

double labeling_energy(const LabelingProblem& problem, const std::vector<int>& label) {
  const double inf = std::numeric_limits<double>::infinity();
  if (static_cast<int64_t>(label.size()) != problem.nodes || static_cast<int64_t>(problem.data.size()) != problem.nodes) return inf;
  for (int p = 0; p < problem.nodes; ++p)
    if (label[p] < 0 || label[p] >= problem.labels || !std::isfinite(data_cost(problem, p, label[p]))) return inf;
  return energy_of(problem, label).total();
}

namespace {

Result<LabelingResult> run_alpha_expansion(const LabelingProblem& problem, const LabelingOptions& options) {
  if (Status s = validate(problem); !s) return s.error();
  if (options.max_cycles < 0) return invalid("max_cycles must be >= 0");
  if (!std::isfinite(options.integer_scale) || options.integer_scale < 0) return invalid("integer_scale must be finite and >= 0");

  std::vector<int> initial;
  if (options.initial.empty()) {
    initial.resize(problem.nodes);
    for (int p = 0; p < problem.nodes; ++p) {
      int best = -1;
      double bc = 0;
      for (auto [l, c] : problem.data[p])
        if (best < 0 || c < bc || (c == bc && l < best)) {
          best = l;
          bc = c;
        }
      initial[p] = best;
    }
  } else {
    if (static_cast<int64_t>(options.initial.size()) != problem.nodes)
      return invalid("initial labeling has " + std::to_string(options.initial.size()) + " entries for " +
                     std::to_string(problem.nodes) + " nodes");
    for (int p = 0; p < problem.nodes; ++p) {
      int l = options.initial[p];
      if (l < 0 || l >= problem.labels || !std::isfinite(data_cost(problem, p, l)))
        return invalid("initial label " + std::to_string(l) + " is not allowed at node " + std::to_string(p));
    }
    initial = options.initial;
  }
  if (options.integer_scale > 0) {
    // Every capacity and every flow must fit an int64 with room: bound the total cost.
    double total = 0;
    for (const auto& d : problem.data)
      for (auto [l, c] : d) total += std::abs(c);
    for (double w : problem.edge_weight) total += 2 * w;
    for (double h : problem.label_cost) total += h * (1.0 + problem.nodes);
    if (total * options.integer_scale > 1e18) return invalid("integer_scale too large for these costs (int64 overflow)");
  }

  LabelingResult out;
  Solver solver(problem, std::move(initial));
  if (options.integer_scale > 0)
    solver.run<long long>(options.max_cycles, options.integer_scale, options.label_order_seed, out);
  else
    solver.run<double>(options.max_cycles, 0.0, options.label_order_seed, out);

  out.label = solver.label();
  Energy e = energy_of(problem, out.label);
  out.data_energy = e.data;
  out.smooth_energy = e.smooth;
  out.label_energy = e.label;
  out.energy = e.total();
  std::vector<char> used(static_cast<size_t>(problem.labels), 0);
  for (int l : out.label) out.labels_used += used[l] ? 0 : 1, used[l] = 1;
  return out;
}

}  // namespace

// Every allocation (the solver's arrays, libmaxflow's graph) is inside: running out of memory
// anywhere is an error value, not an escaped exception (a test limits a child's address space).
Result<LabelingResult> alpha_expansion(const LabelingProblem& problem, const LabelingOptions& options) {
  try {
    return run_alpha_expansion(problem, options);
  } catch (const MaxflowFailed& e) {
    return make_error(ErrorCode::kInvalidArgument, std::string("graph cut: the max-flow graph could not be allocated (") + e.what() +
                                                       "); out of memory: use a smaller model or a machine with more memory");
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::kInvalidArgument, "graph cut: out of memory: use a smaller model or a machine with more memory");
  }
}

}  // namespace zomefab

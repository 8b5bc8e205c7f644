#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "frame/work_frame.hpp"
#include "zomefab/optimize.hpp"

namespace zomefab {

const char* move_name(MoveKind k) {
  static const char* names[] = {"split", "merge", "bridge", "kill", "grow", "unlink"};
  return names[static_cast<int>(k)];
}

Result<Inventory> parse_inventory(const std::string& spec) {
  // Counts are ints: a larger one (a kit times 10^8, "ball,5000000000") overflowed the int
  // (undefined for the kit's product; the file's count wrapped to another number). No one owns
  // more than a million of a part: more is refused.
  constexpr long long kMaxCount = 1'000'000;
  Inventory inv;
  // A named kit, optionally times a count: "basic", "creator1:2".
  const auto colon = spec.find(':');
  const std::string name = spec.substr(0, colon);
  if (const auto kit = find_kit(name)) {
    int most = kit->balls;  // the kit's largest count, times `times` at most kMaxCount
    for (const auto& [part, count] : kit->struts) most = std::max(most, count);
    int times = 1;
    if (colon != std::string::npos) {
      try {
        std::size_t used = 0;
        times = std::stoi(spec.substr(colon + 1), &used);
        if (used != spec.size() - colon - 1 || times < 1 || times > kMaxCount / most) throw std::invalid_argument("count");
      } catch (...) {
        return make_error(ErrorCode::kInvalidArgument, fmt::format("inventory '{}': the kit count must be a whole number from 1 to {}", spec,
                                                                   kMaxCount / most));
      }
    }
    inv.balls = kit->balls * times;
    inv.limits_struts = true;
    for (const auto& [part, n] : kit->struts) inv.struts[part] = n * times;
    return inv;
  }
  std::ifstream in(spec);
  if (!in) return make_error(ErrorCode::kIo, fmt::format("inventory '{}' is neither a kit (basic, creator1, basic:N) nor a readable file", spec));
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  inv.limits_struts = true;
  const auto add = [&](const std::string& part, long long n, const std::string& where) -> Status {
    if (n < 0) return make_error(ErrorCode::kInvalidArgument, fmt::format("inventory {}: negative count", where));
    if (n > kMaxCount) return make_error(ErrorCode::kInvalidArgument, fmt::format("inventory {}: more than {} of a part", where, kMaxCount));
    if (part == "ball" || part == "balls") {
      inv.balls = static_cast<int>(n);
    } else if (find_part(part)) {
      inv.struts[part] = static_cast<int>(n);
    } else {
      return make_error(ErrorCode::kInvalidArgument, fmt::format("inventory {}: '{}' is not a Zome part (B0..B2, Y0..Y2, R00..R2, ball)", where, part));
    }
    return {};
  };
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') {
    try {
      const auto j = nlohmann::json::parse(text);
      for (const auto& [k, v] : j.items()) {
        if (!v.is_number_integer()) return make_error(ErrorCode::kInvalidArgument, fmt::format("inventory {}: '{}' must be a whole number", spec, k));
        if (Status st = add(k, v.get<long long>(), spec); !st) return st.error();
      }
    } catch (const nlohmann::json::exception& e) {
      return make_error(ErrorCode::kFormat, fmt::format("inventory {} is not valid JSON: {}", spec, e.what()));
    }
    return inv;
  }
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.find(',');
    const std::string where = fmt::format("{} line {}", spec, number);
    if (comma == std::string::npos) return make_error(ErrorCode::kFormat, fmt::format("inventory {}: expected 'part,count'", where));
    const std::string part = line.substr(0, comma);
    if (part == "part") continue;  // header
    long long n = 0;
    try {
      std::size_t used = 0;
      std::string count = line.substr(comma + 1);
      while (!count.empty() && std::isspace(static_cast<unsigned char>(count.back()))) count.pop_back();
      n = std::stoll(count, &used);
      if (used != count.size()) throw std::invalid_argument(count);  // "12abc" is not 12
    } catch (...) {
      return make_error(ErrorCode::kFormat, fmt::format("inventory {}: the count is not a number", where));
    }
    if (Status st = add(part, n, where); !st) return st.error();
  }
  return inv;
}

std::vector<std::string> inventory_excess(const Frame& frame, const Inventory& inv) {
  std::vector<std::string> out;
  if (inv.balls && static_cast<int>(frame.balls.size()) > *inv.balls)
    out.push_back(fmt::format("{} balls, inventory {}", frame.balls.size(), *inv.balls));
  if (inv.limits_struts)
    for (const auto& [part, n] : frame.part_counts()) {
      const auto it = inv.struts.find(part);
      const int have = it == inv.struts.end() ? 0 : it->second;
      if (n > have) out.push_back(fmt::format("{} {}, inventory {}", n, part, have));
    }
  return out;
}

Status check_schedule(const AnnealOptions& o) {
  if (!(std::isfinite(o.t_init) && o.t_init > 0) || !(std::isfinite(o.t_end) && o.t_end > 0) || !(o.cooling > 0 && o.cooling < 1) ||
      o.cooling_every < 1)
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("annealing needs --t-init > 0, --t-end > 0 (got {} and {}), a cooling between 0 and 1 and --cooling-every >= 1",
                                  o.t_init, o.t_end));
  return {};
}

Result<AnnealResult> anneal_frame(const Frame& initial, const FreeRegion& region, const SurfaceSamples& samples,
                                  const AnnealOptions& options, const ProgressFn& progress) {
  if (Status st = check_schedule(options); !st) return st.error();
  if (initial.balls.size() < 2) return make_error(ErrorCode::kInvalidArgument, "the frame to optimize has fewer than two balls");
  double weight_sum = 0;
  for (double w : options.move_weights) {
    if (w < 0) return make_error(ErrorCode::kInvalidArgument, "move weights must be >= 0");
    weight_sum += w;
  }
  if (weight_sum <= 0) return make_error(ErrorCode::kInvalidArgument, "at least one move must have a positive weight");

  const auto t0 = std::chrono::steady_clock::now();
  detail::WorkFrame work(initial, region, samples, options);
  detail::Rng rng(options.seed);
  AnnealResult out;
  out.before = work.energy();
  out.n_target = work.n_target();

  double energy = out.before.total;
  // The best frame seen is what is returned (the walk at high temperature may climb and end
  // above its best); it is kept as a snapshot whenever the energy reaches a new low.
  double best_energy = energy;
  Frame best = initial;
  bool pending_best = false;  // the current state is the best seen and has no snapshot yet
  double T = options.t_init;
  const auto total_steps = static_cast<std::int64_t>(
      std::ceil(std::log(options.t_end / options.t_init) / std::log(options.cooling)) * options.cooling_every);
  std::int64_t step = 0;
  while (T >= options.t_end) {
    // Choose a move by weight.
    double pick = rng.uniform() * weight_sum;
    int k = 0;
    while (k + 1 < kMoveKinds && pick >= options.move_weights[static_cast<std::size_t>(k)]) pick -= options.move_weights[static_cast<std::size_t>(k++)];
    MoveStats& stats = out.moves[static_cast<std::size_t>(k)];
    ++stats.proposed;
    auto change = work.propose(static_cast<MoveKind>(k), rng);
    if (!change || !work.valid(*change)) {
      ++stats.invalid;
    } else {
      work.apply(*change);
      const double next = work.total_energy();
      const double delta = next - energy;
      if (delta <= 0 || rng.uniform() < std::exp(-delta / T)) {
        if (delta > 0 && pending_best) {
          // Leaving a new low: snapshot it before the climb (undo, copy, redo; deterministic).
          work.rollback();
          best = work.to_frame();
          pending_best = false;
          work.apply(*change);
        }
        work.commit();
        energy = next;
        ++stats.accepted;
        if (energy < best_energy - 1e-12) {
          best_energy = energy;
          pending_best = true;
        }
      } else {
        work.rollback();
      }
    }
    ++step;
    if (step % options.cooling_every == 0) {
      T *= options.cooling;
      if (progress && step % (options.cooling_every * 20) == 0)
        report(progress, fmt::format("annealing T={:.3g} E={:.4g} parts={}", T, energy, work.ball_count() + work.strut_count()),
               std::min(1.0, static_cast<double>(step) / static_cast<double>(std::max<std::int64_t>(1, total_steps))));
    }
  }
  out.proposals = step;
  out.final_temperature = T;
  if (pending_best) best = work.to_frame();
  out.final_energy = energy;
  out.frame = std::move(best);
  out.after_best = best_energy;
  EnergyOptions eo = options.energy;
  eo.n_target = work.n_target();
  out.after = frame_energy(out.frame, samples, region, eo);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace zomefab

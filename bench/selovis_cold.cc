// The SeLoViS Markov filter on the real room sequences of the COLD database
// (Pronobis and Caputo, IJRR 2009) with a simulated place classifier.
//
//   selovis_cold [--data DIR] [--runs N] [--seed S]
//
// DIR (default ../shared/data/cold_labels) holds cold_labels.csv: the room
// label of every frame of nine runs. Each lab part (Freiburg A and B,
// Ljubljana, Saarbruecken A and B) is one map: its places are the labels
// seen in its runs, its connections the label changes seen between
// consecutive frames (the doors the robot went through).
//
// The simulated classifier is right (top-1) on 80% of the frames. Its
// probability vector is drawn from a Dirichlet centred on the class it
// chose (alpha 2(K-1) on that class, 1 on the others, the largest
// component swapped onto the chosen class). Errors are either independent
// (a uniform wrong class) or in bursts: a two-state chain with mean burst
// length 5 that is wrong 20% of the time, one wrong class per burst.
// The filter runs with the server's default options; the baseline is the
// classifier's own top-1 in the same run.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "server/localization/options.h"
#include "server/localization/place_filter.h"

namespace {

using hyselam::localization::FilterOptions;
using hyselam::localization::PlaceFilter;
using hyselam::localization::TransitionModel;

struct Sequence {
  std::string map;   // lab and part
  std::string name;  // lab/sequence
  std::vector<int> truth;
};

struct MapGraph {
  std::vector<std::string> places;
  std::map<std::string, int> index;
  std::set<std::pair<int, int>> edges;
};

std::string Part(const std::string& lab, const std::string& place) {
  const size_t dash = place.rfind('-');
  const std::string suffix = dash == std::string::npos ? "" : place.substr(dash + 1);
  return suffix == "A" || suffix == "B" ? lab + "-" + suffix : lab;
}

bool Load(const std::string& path, std::vector<Sequence>* sequences,
          std::map<std::string, MapGraph>* maps) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  std::getline(in, line);  // header
  std::map<std::string, size_t> by_name;
  std::map<std::string, std::vector<std::string>> labels;
  std::vector<std::string> order;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream stream(line);
    std::string field;
    while (std::getline(stream, field, ',')) fields.push_back(field);
    if (fields.size() < 5) continue;
    const std::string name = fields[0] + "/" + fields[1];
    if (labels.count(name) == 0) order.push_back(name);
    labels[name].push_back(fields[4]);
  }
  for (const std::string& name : order) {
    const std::string lab = name.substr(0, name.find('/'));
    const std::vector<std::string>& sequence = labels[name];
    Sequence s;
    s.name = name;
    s.map = Part(lab, sequence.front());
    MapGraph& graph = (*maps)[s.map];
    for (const std::string& place : sequence) {
      if (graph.index.count(place) == 0) {
        graph.index[place] = static_cast<int>(graph.places.size());
        graph.places.push_back(place);
      }
      s.truth.push_back(graph.index[place]);
    }
    for (size_t i = 1; i < s.truth.size(); ++i) {
      if (s.truth[i] != s.truth[i - 1]) {
        graph.edges.insert({std::min(s.truth[i], s.truth[i - 1]),
                            std::max(s.truth[i], s.truth[i - 1])});
      }
    }
    sequences->push_back(std::move(s));
  }
  return !sequences->empty();
}

enum class Errors { kIndependent, kBursty };

// The simulated classifier's output for each frame.
std::vector<std::vector<double>> Simulate(const std::vector<int>& truth, int classes, Errors errors,
                                          std::mt19937* random) {
  std::uniform_real_distribution<double> uniform(0, 1);
  std::uniform_int_distribution<int> other(1, classes - 1);
  std::gamma_distribution<double> chosen_gamma(2.0 * (classes - 1), 1.0);
  std::gamma_distribution<double> other_gamma(1.0, 1.0);
  std::vector<std::vector<double>> out;
  bool in_burst = false;
  int burst_shift = 0;
  for (int t : truth) {
    int chosen = t;
    if (errors == Errors::kIndependent) {
      if (uniform(*random) >= 0.8) chosen = (t + other(*random)) % classes;
    } else {
      // Good -> bad 0.05, bad -> good 0.2: bursts of mean length 5, 20% of
      // the frames wrong.
      const bool was = in_burst;
      in_burst = in_burst ? uniform(*random) >= 0.2 : uniform(*random) < 0.05;
      if (in_burst && !was) burst_shift = other(*random);
      if (in_burst) chosen = (t + burst_shift) % classes;
    }
    std::vector<double> p(classes);
    double total = 0;
    for (int k = 0; k < classes; ++k) {
      p[k] = k == chosen ? chosen_gamma(*random) : other_gamma(*random);
      total += p[k];
    }
    for (double& v : p) v /= total;
    const int top = static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
    std::swap(p[top], p[chosen]);
    out.push_back(std::move(p));
  }
  return out;
}

struct Score {
  double frames = 0, raw = 0, filtered = 0;
  void Add(const Score& o) {
    frames += o.frames;
    raw += o.raw;
    filtered += o.filtered;
  }
};

Score Run(const Sequence& s, const MapGraph& graph, Errors errors, const FilterOptions& options,
          std::mt19937* random) {
  const int classes = static_cast<int>(graph.places.size());
  const auto observations = Simulate(s.truth, classes, errors, random);
  auto transitions = TransitionModel::Create(
      classes, {graph.edges.begin(), graph.edges.end()}, options);
  if (!transitions.ok()) {
    std::fprintf(stderr, "%s\n", std::string(transitions.status().message()).c_str());
    std::exit(1);
  }
  PlaceFilter filter(classes);
  Score score;
  for (size_t i = 0; i < s.truth.size(); ++i) {
    const auto& p = observations[i];
    const int top = static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
    const auto step = filter.Update(*transitions, p, std::nullopt, options);
    score.frames += 1;
    score.raw += top == s.truth[i];
    score.filtered += step->place == s.truth[i];
  }
  return score;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = "../shared/data/cold_labels";
  int runs = 10;
  uint32_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--data" && i + 1 < argc) data = argv[++i];
    else if (arg == "--runs" && i + 1 < argc) runs = std::atoi(argv[++i]);
    else if (arg == "--seed" && i + 1 < argc) seed = static_cast<uint32_t>(std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: selovis_cold [--data DIR] [--runs N] [--seed S]\n");
      return 2;
    }
  }
  std::vector<Sequence> sequences;
  std::map<std::string, MapGraph> maps;
  if (!Load(data + "/cold_labels.csv", &sequences, &maps)) {
    std::fprintf(stderr, "cannot read %s/cold_labels.csv\n", data.c_str());
    return 1;
  }
  auto defaults = hyselam::localization::FilterOptionsFrom(
      hyselam::localization::WithDefaults(hyselam::config::LocalizationOptions()));
  const FilterOptions options = *defaults;
  std::printf("COLD label sequences: %zu runs, %zu maps; filter: stay %.2f, jump %.3f, "
              "floor %.2f; %d simulated runs each\n",
              sequences.size(), maps.size(), options.stay_probability,
              options.jump_probability, options.observation_floor, runs);
  for (const auto& [name, graph] : maps) {
    std::printf("  map %-16s %zu places, %zu doors\n", name.c_str(), graph.places.size(),
                graph.edges.size());
  }
  std::printf("\n%-28s %7s | %-24s | %-24s\n", "sequence", "frames", "independent: raw  filt",
              "bursty: raw  filt");
  Score total[2];
  std::mt19937 random(seed);
  for (const Sequence& s : sequences) {
    Score per[2];
    for (int e = 0; e < 2; ++e) {
      for (int r = 0; r < runs; ++r) {
        per[e].Add(Run(s, maps.at(s.map), e == 0 ? Errors::kIndependent : Errors::kBursty,
                       options, &random));
      }
      total[e].Add(per[e]);
    }
    std::printf("%-28s %7zu | %10.3f %7.3f      | %10.3f %7.3f\n", s.name.c_str(), s.truth.size(),
                per[0].raw / per[0].frames, per[0].filtered / per[0].frames,
                per[1].raw / per[1].frames, per[1].filtered / per[1].frames);
  }
  for (int e = 0; e < 2; ++e) {
    const double raw = total[e].raw / total[e].frames;
    const double filtered = total[e].filtered / total[e].frames;
    std::printf("\n%s errors, all frames: classifier %.3f, filtered %.3f: gain %+.1f points, "
                "ratio to the classifier %.3f, errors cut by %.0f%%\n",
                e == 0 ? "independent" : "bursty", raw, filtered, 100 * (filtered - raw),
                filtered / raw, 100 * (1 - (1 - filtered) / (1 - raw)));
  }
  // How much the stay probability and the observation floor matter (the
  // defaults are above).
  std::printf("\nfilter options sweep (all frames, filtered accuracy, %d runs each):\n",
              std::max(1, runs / 2));
  std::printf("  %-6s %-6s %-12s %-8s\n", "stay", "floor", "independent", "bursty");
  for (double stay : {0.9, 0.95, 0.98, 0.99, 0.995}) {
    for (double floor : {0.02, 0.1, 0.2, 0.3, 0.4}) {
      FilterOptions swept = options;
      swept.stay_probability = stay;
      swept.observation_floor = floor;
      swept.jump_probability = std::min(options.jump_probability, (1 - stay) / 2);
      Score sums[2];
      std::mt19937 sweep_random(seed + 1);
      for (const Sequence& s : sequences) {
        for (int e = 0; e < 2; ++e) {
          for (int r = 0; r < std::max(1, runs / 2); ++r) {
            sums[e].Add(Run(s, maps.at(s.map), e == 0 ? Errors::kIndependent : Errors::kBursty,
                            swept, &sweep_random));
          }
        }
      }
      std::printf("  %-6.2f %-6.2f %-12.3f %-8.3f\n", stay, floor,
                  sums[0].filtered / sums[0].frames, sums[1].filtered / sums[1].frames);
    }
  }
  return 0;
}

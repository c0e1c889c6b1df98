// CampaignStatistics: the figures of a campaign per family and controller: runs, runs in which
// the moving arm collided with the 95% Clopper-Pearson upper bound on the per-run collision
// probability, completion time and the paired ratio to the baseline (ssm, same family and seed,
// both done) and the time lost to the objects (against the same controller's reference run, the
// task with no objects) as median, p90 (nearest rank) and worst, and its ratio to the
// baseline's (where the baseline lost at least sim::kLostRatioMinimum), fallbacks, stops,
// unfinished tasks, runs with an object beyond the assumed speed, and the least whole-arm
// clearance; and what the fault families ask for: contacts by class, stops and fallbacks by cause,
// the safety monitor's interventions, faults injected, measurements refused and prediction misses.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "rmpc/campaign/campaign_spec.h"
#include "rmpc/campaign/run_record.h"

namespace rmpc::campaign {

struct Spread {
  int n = 0;  // values it is made of; the rest are NaN when 0
  double median = 0.0, p90 = 0.0, worst = 0.0;
};

// Summed over the runs, by control::StopCause and control::FallbackCause.
struct StopCounts {
  long at_base = 0, critical = 0, object_lost = 0, never_valid = 0;
};
struct FallbackCounts {
  long failed = 0, over_time = 0, over_iterations = 0, injected = 0;
};

struct FamilyStatistics {
  std::string family, controller;
  int runs = 0;
  int collided = 0;              // runs with a collision of the moving arm
  double collision_upper = 0.0;  // 95% upper bound on the per-run probability of one
  int struck = 0;                // runs in which an object walked into the stopped arm
  Spread completion;             // (s) over the runs done
  Spread ratio;                  // completion / the baseline's (worst: the largest)
  Spread lost;                   // (s) completion - the reference run's (same controller)
  // Its time lost over the baseline's on the same seed (sim::lost_ratio: where the baseline lost
  // at least sim::kLostRatioMinimum).
  Spread lost_ratio;
  long fallbacks = 0, stops = 0;
  int unfinished = 0;
  int beyond_assumed_speed = 0;
  double least_clearance = 0.0;  // (m) +inf when no object was ever present
  // Summed over the runs: contact episodes of the moving arm and those no stop could avoid,
  // stops and fallbacks by cause, the commands the safety monitor replaced, faults injected and
  // measurements the guard refused.
  long collisions = 0, unavoidable = 0;
  StopCounts stops_by;
  FallbackCounts fallbacks_by;
  long monitor_interventions = 0;
  long faults_injected = 0, measurements_rejected = 0;
  // The runs not done (unfinished) that ended blocked at a station, and in a protective stop; the
  // rest ran out of time. And the blockages over the runs.
  int ended_blocked = 0, ended_stopped = 0;
  long blocks = 0;
  long prediction_misses = 0;
  int with_miss = 0;    // runs with a prediction miss
  int below_floor = 0;  // runs with a sampled state below the workspace floor
};

// Per family (the reference first, then the spec's order) and controller (its order), over the
// records of the spec's runs.
std::vector<FamilyStatistics> campaign_statistics(const CampaignSpec& spec,
                                                  const std::vector<RunRecord>& records);

void print_campaign_table(std::FILE* out, const std::vector<FamilyStatistics>& rows);
// The contacts, causes, faults and prediction misses of the same rows, why runs were not done
// (blocked, stopped or out of time) and the blockages, with the median ratio to the baseline.
void print_causes_table(std::FILE* out, const std::vector<FamilyStatistics>& rows);

}  // namespace rmpc::campaign

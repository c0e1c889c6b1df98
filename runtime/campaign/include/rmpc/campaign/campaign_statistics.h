// CampaignStatistics: the figures of a campaign per family and controller: runs, runs in which
// the moving arm collided with the 95% Clopper-Pearson upper bound on the per-run collision
// probability, completion time and the paired ratio to the baseline (ssm, same family and seed,
// both done) and the time lost to the objects (against the same controller's reference run, the
// task with no objects) as median, p90 (nearest rank) and worst, fallbacks, stops, unfinished
// tasks, runs with an object beyond the assumed speed, and the least whole-arm clearance.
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

struct FamilyStatistics {
  std::string family, controller;
  int runs = 0;
  int collided = 0;              // runs with a collision of the moving arm
  double collision_upper = 0.0;  // 95% upper bound on the per-run probability of one
  int struck = 0;                // runs in which an object walked into the stopped arm
  Spread completion;             // (s) over the runs done
  Spread ratio;                  // completion / the baseline's (worst: the largest)
  Spread lost;                   // (s) completion - the reference run's (same controller)
  long fallbacks = 0, stops = 0;
  int unfinished = 0;
  int beyond_assumed_speed = 0;
  double least_clearance = 0.0;  // (m) +inf when no object was ever present
};

// Per family (the reference first, then the spec's order) and controller (its order), over the
// records of the spec's runs.
std::vector<FamilyStatistics> campaign_statistics(const CampaignSpec& spec,
                                                  const std::vector<RunRecord>& records);

void print_campaign_table(std::FILE* out, const std::vector<FamilyStatistics>& rows);

}  // namespace rmpc::campaign

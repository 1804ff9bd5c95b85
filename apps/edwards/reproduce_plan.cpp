// The lengths of `edwards reproduce`'s stages, and why (reproduce_plan.hpp).
#include "reproduce_plan.hpp"

namespace edwards::cli {

// Forces (reduced units, R_u = R1). The paper's 1.7e-5 and 2.6e-5 are in its own units, which
// docs/units.md infers to be R_u = R1 + R2: they are 5.0e-5 and 7.6e-5 here, 5-8 % of the mean
// contact force (9.5e-4). Their twin response is resolved only with many origins; the first
// force, 1e-4 (10 %, still inside linear response: the drift f sqrt(B) over a window stays below
// T_dyn / 3), is the best resolved and is the anneal's T_dyn (it reads f0). Quick: 1e-4 alone,
// 8 trajectories x 8 origins of 0.3 strain (~1.5 M steps at t_c / 25, ~11 s on one core). With 4,
// the large grains' T_dyn had a heavy tail: over 24 seeds its scatter was 1.3 times its errors and
// 4 seeds landed above 2.2e-4 (mean 1.43e-4); with 8 the scatter halves (0.23e-4 against 0.48e-4,
// now equal to the errors, 0.23e-4) and the largest relative error is 26 %. Full: three
// forces, 8 trajectories x 16 origins of 0.5 strain (~17 M steps). The frictional stage runs
// beside it: 20 origins of one strain (3.9 M frictional steps; with 30 it took 14 min and held
// the fdt part of the full run beyond 12 minutes on 2 cores), on the frictional packing (10 MPa
// during shear), at 2e-4 and 1e-4: they agree (12 origins: 1.34e-4 +- 0.39e-4 and 1.44e-4 +-
// 0.66e-4, large grains), while 6e-4 (chosen for the 140 MPa packing of before) gave twice that,
// out of linear response.
stage_plan reproduce_plan(bool quick) {
  // Population: the curve's branches leave from the melt (T* = T_aux = 1e-3, both starts melted),
  // T* from T_dyn / 100 to 100 T_dyn, as independent annealing runs (no reweighting): at the
  // paper's A the structure is frozen and T* selects nothing, and population annealing's weights
  // degenerate to one family across the freeze-out, which leaves no error bar (docs/tutorial.md
  // 4b, "From the melt"). The paper's protocol itself runs in stage 4 (anneal). Full: 16
  // replicas per start, 7 points (1.2e7 replica-steps; 24 took 13.8 min of a full run on a shared
  // machine: 16 leave time for the replica exchange, stage 6); quick: 8 replicas, every stage at
  // 0.05 of its default length (4.9e5 replica-steps: a smoke run).
  const std::vector<std::string> population_common{"--curve-from", "melt", "--no-reweight", "--no-paper-paths",
                                                   "--curve-span", "100", "--shear-after-strain", "1"};
  std::vector<std::string> population_quick{"--replicas", "8", "--scale", "0.05", "--curve-points", "6",
                                            "--bootstrap", "100"};
  std::vector<std::string> population_full{"--replicas", "16", "--equilibrate-steps", "20000", "--path-steps", "10000",
                                           "--t-aux-ramp-steps", "40000", "--hold-end-steps", "2000",
                                           "--quench-steps", "5000", "--curve-points", "7", "--shear-frames", "128"};
  population_quick.insert(population_quick.end(), population_common.begin(), population_common.end());
  population_full.insert(population_full.end(), population_common.begin(), population_common.end());
  // Rate sweep (paper units 3e-5 to 1e-3 around its 1e-4): the cost of a point is proportional to
  // 1 / rate (windows are in strain), so the slowest rate is 70 % of it; the sweep runs its points
  // one at a time, as one single-core run of reproduce's queue. f = 1e-4 as the frictionless stage's
  // first force (linear response: the drift f sqrt(B) per window stays below T_dyn / 3 at every
  // rate, B per strain being about the same). Quick: a smoke run (3 rates, one trajectory of 3
  // origins of 0.05 strain, ~0.1 M steps, 18 s at load 10): the pipeline and T_kin, not T_dyn.
  // Full: 4 trajectories x 4 origins of 0.4 strain (7.8 M steps, 46 % of the frictionless stage's
  // 17 M on twice its threads: ~3 min at that stage's speed; measured 126 s of CPU, 5.6 min wall
  // at load 9). Errors 20-30 % on the small grains' T_dyn, more on the large (docs/tutorial.md 3b).
  const sweep_stage sweep_quick{{1e-4, 3e-4, 1e-3}, 3, 20, 1, 0.05, 0.05, "1e-4"};
  const sweep_stage sweep_full{{3e-5, 1e-4, 3e-4, 1e-3}, 4, 50, 4, 0.4, 0.5, "1e-4"};
  // Replica exchange over blocked states (docs/tutorial.md 4c) with runs of single-grain moves
  // (`grains`): one grain at a time is what lets x0 forget its start (an all-grain walk is held to
  // steps of 0.01-0.05 smaller radii by the overlap cap and never does; 4c, "The hot end"), and
  // where E does not hold x0 (the hot levels) a trial makes many such moves for the price of one
  // FIRE, so the sheared start's hot chains forget their frames in tens of sweeps instead of the
  // thousands one move per trial needs (4c, "Runs of single-grain moves"). The cost is FIRE from
  // every trial x0 (FIRE 2.0: about 6,000 steps each at the servoed packing; 160 sweeps, 19,212
  // trials, took 640 s on 2 threads, FIRE 1's 22,900 steps each 2,359 s). Quick: 3 ladders of 3
  // levels, 6 sweeps (a smoke run of ~110 trials, ~10 s), the step starting at its largest, 2
  // smaller radii, so that the 3 sweeps of burn-in can double the hot level's moves per trial
  // (from 0.5 it never got there). Full: 6 ladders of 10 levels from T_dyn / 30 to 120 T_dyn (the
  // issue's T_dyn / 30 .. 30 T_dyn, and the hot end where the shear's inherent structures sit,
  // 20-30 T_dyn), 180 sweeps: 21,600 trials. The coldest level is the slowest to forget its start
  // (docs/tutorial.md 4c: the starts differed there at 160 sweeps), so the 1.2 times faster FIRE
  // evaluation (febf28c) went into 20 more sweeps rather than into the pooled stage, where one
  // more packing would not move its error measurably (docs/tutorial.md 3).
  const std::vector<std::string> exchange_common{"--no-paper-paths", "--no-hessian", "--exchange-move", "grains",
                                                 "--shear-after-strain", "1"};
  std::vector<std::string> exchange_quick{"--replicas", "3", "--curve-points", "3", "--exchange-sweeps", "6",
                                          "--curve-span", "100", "--shear-frames", "8", "--bootstrap", "100",
                                          "--exchange-step", "2"};
  std::vector<std::string> exchange_full{"--replicas", "6", "--curve-points", "10", "--curve-centre", "2",
                                         "--curve-span", "60", "--exchange-sweeps", "180", "--shear-frames", "128",
                                         "--exchange-step", "0.5"};
  exchange_quick.insert(exchange_quick.end(), exchange_common.begin(), exchange_common.end());
  exchange_full.insert(exchange_full.end(), exchange_common.begin(), exchange_common.end());
  // The inherent structures of the shear (populations and exchange): the frames of a long plain
  // shear of the packing, one every 0.5 strain after the first strain (its transient). The fdt
  // file keeps a frame of its first trajectory only (16 in the full run), which left the
  // inherent-structure energy, and so T* at it, with an error of 11 %. Full: 65 strain, 128
  // frames (~2 M steps at t_c / 25, half a minute on one core, beside the annealing); quick: 9 strain, 16.
  // Pooled packings (seeds seed + 10 + k, the campaign of docs/tutorial.md 3 with fewer
  // trajectories). Many packings of few trajectories rather than few of many: trajectories of
  // one packing share an offset of T_dyn (its volume and structure), so the pool's errors delete
  // one packing at a time, which needs at least 4 of them (docs/tutorial.md 3, "Errors over
  // packings"). Full: 9 trajectories x 16 origins of 0.5 strain per packing (48 trajectories of
  // one packing took 22-26 min on 2 cores and gave the ratio to 0.026 at f = 1e-4, 0.032 at
  // 7.6e-5), the paper's two forces on every packing and 1e-4 on the first few (below); quick:
  // 4 packings x 1 trajectory x 3 origins of 0.1 strain at 1e-4 (a smoke run of the grouping by
  // packing; its servo shears 0.5 strain instead of 2: the quick run took 92 s instead of 102).
  // The pooled stage measures along x and z at once (fdt --axes xz): the same steps give the
  // species ratio of the two axes' mean curves, x alone (the paper's axis), z alone and the isotropy
  // test T_z / T_x. Over the 20 packings of seeds 11-30 (docs/tutorial.md 3, "Two axes at once"),
  // x alone is somewhat noisier than in an x-only run (the z force perturbs the x motion too), and
  // the two axes' mean took the ratio to 0.019, 0.036 and 0.040 at 1e-4, 5e-5 and 7.6e-5 against
  // the x-only runs' 0.025, 0.070 and 0.037, for the same 138 s per packing. T_z exceeds T_x by
  // 5-13 % (2.4-4.1 sigma at 1e-4), so the mean is the mean of two axes, not the temperature of either.
  const pooled_stage pooled_quick{4, 0, {3, 20, 1, 0.1, 0.1, {"1e-4"}, "xz"}, {}, 0.5};
  // The statistics go where the errors are. With every packing at all three forces, seeds 11-22
  // of the campaign above gave the species ratio to 0.019, 0.056 and 0.054 at 1e-4, 5e-5 and
  // 7.6e-5 (8 packings: 0.027, 0.079, 0.064; 16: 0.018, 0.046, 0.050, a full run of about 33
  // min): 1e-4 far inside the target 0.05, the paper's two forces outside it. Over the
  // campaign's seeds 11 to N (`edwards pool` of those runs) the paper's forces reach 0.046 /
  // 0.050 with 16 packings, 0.043 / 0.047 with 17, 0.040 / 0.045 with 18, 0.036 / 0.040 with 20,
  // while 1e-4 gets 0.046 from 4 packings and 0.028 from 6. So 17 packings run the paper's forces
  // and the first 4 of them 1e-4 as well (pooled per force: 0.046 at 1e-4, 0.043 / 0.047 at the
  // paper's, from the campaign's runs of seeds 11-14 with three forces and of 15-27 with their
  // 1e-4 series removed). The cost, in strain per trajectory: 1 of transient + 16 origins x 0.5
  // x (forces + the unperturbed window), 33 at three forces, 25 at two; over the packings 4 x 33
  // + 13 x 25 = 457 against 12 x 33 = 396 before (1.15 times) and 16 x 33 = 528. Measured, the
  // full run at d4bcfd1: 29.4 min (the queue 1,032 s against 904; the exchange, with FIRE's larger
  // step, 528 s against 650), and the pool gives exactly the numbers above: a run's branches at
  // one force do not depend on its other forces (the signs are drawn per trajectory and axis).
  const pooled_stage pooled_full{17, 4, {16, 100, 9, 0.5, 1.0, {"5e-5", "7.6e-5"}, "xz"}, {"1e-4"}};
  // The anneal (the paper's protocol, stage 4): quick at 0.1 of its length (357,000 sampler
  // steps, a smoke run; 0.15 held the quick run's stage 4 at ~25 s against the frames' shear's ~15).
  if (quick)
    return {{8, 50, 8, 0.3, 1.0, {"1e-4"}}, {6, 50, 1, 0.3, 0.2, {"2e-4", "1e-4"}}, pooled_quick, sweep_quick, "0.1",
            population_quick, exchange_quick, "9"};
  return {{16, 100, 8, 0.5, 1.0, {"1e-4", "5e-5", "7.6e-5"}}, {20, 100, 1, 1.0, 1.0, {"2e-4", "1e-4"}}, pooled_full,
          sweep_full, "1", population_full, exchange_full, "65"};
}

}  // namespace edwards::cli

// swap_sim: the simulator. Two modes:
//   swap_sim --world W --path P.csv --out DIR   offline replay of a path (see replay.hpp)
//   swap_sim --world W --describe               the world's semantics and reachability as JSON
//   swap_sim [--config F] [--domain N] [--world W] [--duration S] [--out DIR] [--seed N]
//            [--real-time-factor F] [--sensor NAME] [--lidar-rate HZ] [--label-noise SHARE] [--odometry-drift PERCENT]
//            [--gimbal MIN:MAX] [--state-dir DIR]
//            [--vehicle direct|px4] [--px4-release v1.15|v1.16]
//                                               the simulated robot over DDS
#include <algorithm>
#include <string>
#include <vector>

#include "dds/service.hpp"
#include "sim/replay.hpp"
#include "sim/sim_node.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const bool offline = std::any_of(args.begin(), args.end(), [](const std::string& a) {
    return a == "--path" || a == "--describe";
  });
  if (offline) return swap::sim::replayMain(args);
  return swap::dds::runService<swap::sim::SimNode>(
      "swap_sim", argc, argv,
      {"swap_sim: the simulated robot - clock, vehicle state, segmented lidar clouds, camera views, "
       "ground-truth metrics; flies the path commands. Offline modes: swap_sim --path P.csv ... and "
       "swap_sim --describe ... (swap_sim --describe --help)",
       {{"--world", "world", "world file"},
        {"--duration", "duration_s", "[s] stop after this simulated time; 0 = run until stopped"},
        {"--out", "output_dir", "metrics.csv and summary.json written here on stop"},
        {"--seed", "seed", "lidar noise seed"},
        {"--real-time-factor", "real_time_factor", "simulated seconds per wall second; 0 = unpaced"},
        {"--sensor", "sensor",
         "the range sensor: a preset of <data dir>/sensors/ (os0-128, vlp-16, d455, ...) or a file"},
        {"--lidar-rate", "lidar_rate_hz", "[Hz] range sensor frames per second (default: the sensor's)"},
        {"--label-noise", "label_noise", "share of semantic points mislabelled or unlabelled (default: the sensor's)"},
        {"--odometry-drift", "odometry.drift_percent",
         "[% of distance flown] the pose estimate's drift (vehicle direct)"},
        {"--gimbal", "vehicle.gimbal_pitch_range_deg", "MIN:MAX camera pitch range [deg] (0:0 = a level camera)", false,
         ':'},
        {"--state-dir", "state_dir", "checkpoint kept here and resumed at start"},
        {"--vehicle", "vehicle_interface",
         "direct (fly swap's path commands) or px4 (an emulated PX4 for swap_vehicle_px4)"},
        {"--px4-release", "px4.release", "the emulated PX4's release: v1.15 or v1.16"}}});
}

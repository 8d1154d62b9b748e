// Sensor models for synthetic trials (`subsim synthesize`): per channel a sample rate, white
// noise σ, a constant bias and a dropout probability. Deterministic for a seed on any platform
// (std::mt19937_64 and a Box-Muller transform written here, not std::normal_distribution,
// whose algorithm the standard leaves open).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fitting/measurements.h"
#include "model/maneuver.h"
#include "model/vehicle.h"

namespace subsim {

struct ChannelSensor {
  Column channel = cT;
  double rate = 1.0;     // Hz
  double sigma = 0.0;    // in the channel's output unit (docs/cli.md), after unit conversion
  double bias = 0.0;     // the same unit
  double dropout = 0.0;  // probability that a sample is missing
};

struct SensorModel {
  std::string name, file;
  std::vector<ChannelSensor> channels;
};

// Reads a sensor file (docs/files.md). `units` in the file (si or fss) says the unit of the
// length and speed σ and biases; they are converted to the vehicle's units. Throws InputError.
SensorModel load_sensors(const std::string& path, const Vehicle& vehicle);

// Samples the trajectory of (vehicle, maneuver) with the sensors: the simulator is run with
// output at every sample time (exact values, no interpolation), then noise, bias and dropouts.
Measurements synthesize(const Vehicle& v, const Maneuver& m, const SimSettings& s,
                        const SensorModel& sensors, std::uint64_t seed);

}  // namespace subsim

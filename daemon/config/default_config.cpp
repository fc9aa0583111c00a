// default_config.cpp: the embedded default configuration — the text of config/spmscand.json.
#include "config/config.hpp"

namespace spmscan::config {

// Byte-identical to config/spmscand.json (tests/service/test_config.cpp compares them).
const char* embedded_default() {
  return R"json({
  "engine": {
    "sample_rate_hz": 100000,
    "period_s": 0.004,
    "lead_periods": 32,
    "rt_priority": 80,
    "lock_memory": true,
    "cpu": -1,
    "stack_bytes": 262144,
    "heartbeat_timeout_s": 1.0,
    "underrun_fault_s": 0.1
  },
  "driver": {
    "name": "sim",
    "options": { "fifo_samples": 16384 }
  },
  "voltage_reference": "amplifier_output",
  "limits": {
    "x": { "min_V": -300, "max_V": 300, "slew_V_per_s": 200000, "park_V": 0 },
    "y": { "min_V": -300, "max_V": 300, "slew_V_per_s": 200000, "park_V": 0 },
    "z": { "min_V": -10, "max_V": 10, "slew_V_per_s": 200000, "park_V": 0 },
    "centre_slew_nm_s": 10000,
    "size_slew_nm_s": 10000,
    "rotation_slew_deg_s": 60
  },
  "defaults": {
    "frame": {
      "centre_x_nm": 0,
      "centre_y_nm": 0,
      "size_x_nm": 1000,
      "size_y_nm": 1000,
      "angle_deg": 0,
      "pixels_per_line": 128,
      "lines": 128,
      "line_rate_hz": 2,
      "backward_speed_ratio": 1,
      "overscan": 0.05
    },
    "mode": { "mode": "raster" },
    "window": { "calibration": [1, 0, 0, 1], "plane_gx": 0, "plane_gy": 0, "z_volts_per_nm": 1 },
    "drift": { "velocity_nm_s": { "x": 0, "y": 0 }, "table": [] },
    "correction": { "slew_V_per_s": 1000, "settle_s": 0.05, "error_per_open_span": 0.01, "max_error_nm": 0 },
    "hce_enabled": true,
    "profile": "default"
  },
  "profiles": {
    "default": {
      "description": "identified by fit_loop from a 1 Hz ±300 V cycle of the sim driver's true displacement",
      "x": { "a": 31.26, "bx": 299.91, "by": 953.93, "m": 1, "n": 5, "dalpha1_rad": -1.4624, "dalpha2_rad": -0.3873 },
      "y": { "a": 31.26, "bx": 299.91, "by": 953.93, "m": 1, "n": 5, "dalpha1_rad": -1.4624, "dalpha2_rad": -0.3873 },
      "minor_split_exponent": 1.0
    }
  },
  "api": {
    "socket_group": "",
    "tcp": { "enabled": false, "address": "127.0.0.1", "port": 7766, "allow_remote": false, "token_file": "" },
    "max_batch": 64,
    "max_line_bytes": 1048576,
    "send_queue_messages": 256,
    "max_clients": 128,
    "max_status_rate_hz": 50
  },
  "log_level": "info"
}
)json";
}

}  // namespace spmscan::config

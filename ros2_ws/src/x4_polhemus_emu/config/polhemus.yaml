# Default parameters of x4_polhemus (x4_polhemus_emu); each is declared with its type, range and
# description in the node (ros2 param describe /x4_polhemus <name>).
# Use: ros2 run x4_polhemus_emu <executable> --ros-args --params-file <this file>
x4_polhemus:
  ros__parameters:
    lockstep: false  # publish at sampling (delivery time in-band) instead of at delivery [-] (allowed: true or false; read-only: start-up only)
    model: fastrak  # tracker model [-] (allowed: a string one of fastrak, ideal; read-only: start-up only)
    seed: 0  # noise seed (same seed, same noise) [-] (allowed: an integer in [0, 2147483647]; read-only: start-up only)
    frame_id: world  # frame of the published pose (Fastrak aligned with the world) [-] (allowed: a string; read-only: start-up only)
    sample_period_s: 0.017  # PC request period [s] (the tracker cycles at 120 Hz) (allowed: a number in [0.008333333333333333, 1.0] s; read-only: start-up only)
    baud: 115200  # RS-232 baud rate [bit/s] (allowed: an integer one of 2400, 4800, 9600, 19200, 38400, 57600, 115200 bit/s; read-only: start-up only)
    processing_latency_s: 0.004  # tracker latency before transmission [s] (allowed: a number in [0.0, 0.1] s; read-only: start-up only)
    record_bytes: 47  # bytes per record [B] (allowed: an integer in [5, 1000] B; read-only: start-up only)
    source_position_m: [0.0, 0.0, -0.1]  # source position, world [m] (allowed: a list of 3 values, each a number in [-10.0, 10.0] m; read-only: start-up only)
    hemisphere: [0.0, 0.0, 1.0]  # hemisphere direction (H command; normalized, non-zero) [-] (allowed: a list of 3 values, each a number in [-100.0, 100.0]; read-only: start-up only)
    workspace_radius_m: 0.45  # usable sphere radius [m] (allowed: a number in [0.01, 10.0] m; read-only: start-up only)
    max_range_m: 1.52  # no record beyond this range [m] (>= workspace_radius_m) (allowed: a number in [0.01, 10.0] m; read-only: start-up only)
    pos_noise_ref_m: 0.000762  # position noise RMS at ref range [m] (allowed: a number in [0.0, 0.1] m; read-only: start-up only)
    ang_noise_ref_rad: 0.002617993877991494  # angle noise RMS at ref range [rad] (allowed: a number in [0.0, 0.1] rad; read-only: start-up only)
    ref_range_m: 0.762  # reference range of the noise spec [m] (allowed: a number in [0.01, 10.0] m; read-only: start-up only)
    pos_noise_exp: 4.0  # position noise range exponent [-] (allowed: a number in [0.0, 8.0]; read-only: start-up only)
    ang_noise_exp: 3.0  # angle noise range exponent [-] (allowed: a number in [0.0, 8.0]; read-only: start-up only)
    pos_noise_floor_m: 0.001  # position noise floor RMS [m] (allowed: a number in [0.0, 0.1] m; read-only: start-up only)
    ang_noise_floor_rad: 0.0004363323129985824  # angle noise floor RMS [rad] (allowed: a number in [0.0, 0.1] rad; read-only: start-up only)
    quantize_record: true  # apply the ASCII record resolution [-] (allowed: true or false; read-only: start-up only)
    stall_windows: [0.0, 0.0]  # fault injection: flat [t0, t1, ...] s, no record for t0 <= t < t1 [s] (allowed: a list of any number of values, each a number in [0.0, 1000000.0] s; read-only: start-up only)

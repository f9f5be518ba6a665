# Position fixes for bench_fixes on presets that have none (bench/run): surface GNSS at the first
# and last ping (1.5 m) with the INS initialised from the first, USBL every 10 s (2 m, 3 % outliers
# of 10-40 m); the simulator's defaults otherwise (docs/simulator.md).
fixes:
  surface_gnss: true
  usbl_interval_s: 10

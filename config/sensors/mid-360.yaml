# Livox Mid-360 (user manual): non-repetitive scanning over 360 x 59 deg (-7 to 52 deg),
# 200 000 points per second accumulated into 10 Hz frames (20 000 points each, a different
# pattern every frame), 0.1 m to 40 m at 10 % reflectivity; range precision 2 cm (1 sigma at 10 m).
# The pattern here: a low-discrepancy sequence over the field of view (uniform per solid angle),
# continued frame after frame, where the real one is a rosette denser at the centre.
name: mid-360
pattern: rosette
horizontal_fov_deg: 360
elevation_deg: [-7, 52]
channels: 1
columns: 20000
range_m: [0.3, 40]             # 0.1 m blind zone; below 0.3 m the returns are the robot's own
rate_hz: 10
noise:
  sigma_m: 0.01
  sigma_per_m: 0.001
  dropout: 0.01
  grazing_limit_deg: 80
  mixed_pixels: 0.5

# A UCR-style log timed by its sample index, with the newer optional keys.
name: ucr-index
header: true
columns:
  time: time_index
  gyro: [gx, gy, gz]
  accel: [ax, ay, az]
time_unit: samples
rate_hz: 100
gyro_unit: rad/s
accel_unit: m/s^2
axes: [x, y, z]
accel_range_g: 16
mount_yaw_deg: -12.5

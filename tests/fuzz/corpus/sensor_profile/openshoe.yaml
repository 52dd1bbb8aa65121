# OpenShoe foot-mounted IMU log (OpenShoeDataSet.txt of the OpenShoe_C port): no header,
# six comma-separated columns ax, ay, az (m/s^2), gx, gy, gz (rad/s), CRLF line ends.
# There is no time column: sample k is at k / rate_hz.
name: openshoe
header: false
delimiter: ","
columns:
  accel: [0, 1, 2]     # 0-based column indices
  gyro: [3, 4, 5]
rate_hz: 820
gyro_unit: rad/s
accel_unit: m/s^2
# Gravity reads on +z at rest (az about +9.8 m/s^2): already z up.
axes: [x, y, z]

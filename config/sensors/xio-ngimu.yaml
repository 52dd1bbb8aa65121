# x-io Technologies NGIMU, CSV as exported by the NGIMU GUI (x-io Gait-Tracking data set).
# Header: Time (s),Gyroscope X (deg/s),...,Accelerometer X (g),...; no magnetometer columns.
# Timestamps are irregular (about 400 Hz) and sometimes repeat; they are passed on as is.
name: xio-ngimu
header: true
delimiter: ","
columns:
  time: Time (s)
  gyro: [Gyroscope X (deg/s), Gyroscope Y (deg/s), Gyroscope Z (deg/s)]
  accel: [Accelerometer X (g), Accelerometer Y (g), Accelerometer Z (g)]
time_unit: s
gyro_unit: deg/s
accel_unit: g          # x 9.80665 m/s^2
# Right-handed and z up: at rest the accelerometer reads +1 g in total with z about +0.83 g.
# The sensor's x is not the toe here (the strides run about +19 deg from it): the track
# estimates that mount yaw from the strides (docs/conventions.md); positions do not depend on it.
axes: [x, y, z]
# NGIMU gyro full scale.
gyro_range_deg_s: 2000
# Accelerometer full scale: the NGIMU's is +-16 g (datasheet). The older x-IMU clips at 8 g:
# a profile for it says accel_range_g: 8. The bundled walks peak at 5.2 g, nothing clips.
accel_range_g: 16

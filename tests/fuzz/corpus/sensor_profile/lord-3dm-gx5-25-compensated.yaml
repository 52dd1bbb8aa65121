# LORD MicroStrain 3DM-GX5-25, SensorConnect CSV of the device filter's compensated channels
# (walks 42 and 43 of the gait-driven-inertial-navigation dataset).
# Header: Time, then for each channel "inertial-<model>.<serial>:<name>" followed by its
# "...:<name>:valid" flag: estCompensatedAccelX..Z (m/s^2), estAngularRateX..Z (rad/s, the
# device filter's bias-compensated rate), estRoll/Pitch/Yaw (ignored: the filter does its
# own attitude). No magnetometer channel in this set. 250 Hz.
# Only the attitude channels' valid flags are ever 0 in these logs (the device filter's
# estimate while it re-converges); the rate and acceleration channels stay valid.
name: lord-3dm-gx5-25-compensated
header: true
delimiter: ","
columns:
  time: Time
  gyro: [estAngularRateX, estAngularRateY, estAngularRateZ]
  accel: [estCompensatedAccelX, estCompensatedAccelY, estCompensatedAccelZ]
time_unit: s
gyro_unit: rad/s
accel_unit: m/s^2      # already SI
# The same NED-style device frame as the scaled channels (x forward, y right, z down).
axes: [x, -y, -z]
# The unit's gyro range: the rates clip at about +-8.8 rad/s (500 deg/s) in brisk swings.
gyro_range_deg_s: 500

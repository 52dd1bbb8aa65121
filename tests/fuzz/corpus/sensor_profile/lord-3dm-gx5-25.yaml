# LORD MicroStrain 3DM-GX5-25, logged with SensorConnect and exported as CSV.
# Header: Time,inertial-6253.76535:scaledAccelX,...:scaledGyroX..Z,...:scaledMagX..Z,...:roll,pitch,yaw
# Column names match a header field equal to the name or ending in ":" + name, so the
# device id prefix ("inertial-<model>.<serial>:") does not tie the profile to one unit.
# The estimated roll/pitch/yaw columns are ignored: the filter does its own attitude.
name: lord-3dm-gx5-25
header: true
delimiter: ","
columns:
  time: Time
  gyro: [scaledGyroX, scaledGyroY, scaledGyroZ]
  accel: [scaledAccelX, scaledAccelY, scaledAccelZ]
  mag: [scaledMagX, scaledMagY, scaledMagZ]
time_unit: s
gyro_unit: rad/s
accel_unit: g          # x 9.80665 m/s^2
mag_unit: gauss        # x 100 uT
# The device frame is NED style: x forward, y right, z down. At rest the accelerometer reads
# about 1 g along -z (spread over x and z by the tilt of the shoe mount), so y and z flip.
axes: [x, -y, -z]
# This unit's gyro range: the logs clip at about +-8.75 rad/s (500 deg/s) in brisk swings.
gyro_range_deg_s: 500

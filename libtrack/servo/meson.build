# Servo controllers: the generic layer, the protocol encoders, the serial
# backends and the dry run always; the Maestro's native-USB backend only
# when libusb is found (usb_dep, from libtrack/meson.build).
lt_sources += files(
  'servo.c',
  'serial.c',
  'maestro.c',
  'maestro_serial.c',
  'ssc32.c',
  'dryrun.c',
)
if usb_dep.found()
  lt_sources += files('maestro_usb.c')
endif

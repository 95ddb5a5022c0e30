# libtrack-servo (lt-servo.h): the servo controllers that point the camera,
# a library of its own so that libtrack, the compute library, does no
# device I/O and links no libusb.  The generic layer, the protocol
# encoders, the serial backends (termios) and the dry run always; the
# Maestro's native-USB backend only when libusb is found.  It links
# libtrack for lt_last_error(), where its messages go too.

usb_dep = dependency('libusb-1.0', required : get_option('usb'))
servo_conf = configuration_data()
servo_conf.set('LT_HAVE_LIBUSB', usb_dep.found() ? 1 : 0)
configure_file(output : 'lt-servo-config.h', configuration : servo_conf)

lt_servo_sources = files(
  'servo.c',
  'serial.c',
  'maestro.c',
  'maestro_serial.c',
  'ssc32.c',
  'dryrun.c',
)
if usb_dep.found()
  lt_servo_sources += files('maestro_usb.c')
endif

lt_servo_public_headers = files('include/libtrack/lt-servo.h')
install_headers(lt_servo_public_headers, subdir : 'libtrack')

lt_servo_inc = include_directories('include', '.')

# As for libtrack: the tests and fuzzers link the internal static library
# (with libtrack's), everyone else the shared one, which exports only the
# LT_API symbols of lt-servo.h.
libtrack_servo_internal = static_library('track-servo-internal',
  lt_servo_sources,
  include_directories : [lt_servo_inc, lt_inc],
  c_args : lt_c_args,
  dependencies : [usb_dep],
  gnu_symbol_visibility : 'hidden',
  pic : true)

libtrack_servo = library('track-servo',
  link_whole : libtrack_servo_internal,
  link_with : libtrack,
  dependencies : [usb_dep],
  gnu_symbol_visibility : 'hidden',
  version : meson.project_version(),
  install : true)

libtrack_servo_dep = declare_dependency(link_with : libtrack_servo,
  include_directories : include_directories('include'),
  dependencies : [libtrack_dep])
libtrack_servo_internal_dep = declare_dependency(
  link_with : libtrack_servo_internal,
  include_directories : lt_servo_inc,
  dependencies : [libtrack_internal_dep, usb_dep])
meson.override_dependency('libtrack-servo', libtrack_servo_dep)

pkg.generate(libtrack_servo,
  name : 'libtrack-servo',
  description : 'Servo controllers (Pololu Maestro, Lynxmotion SSC-32) ' +
    'for libtrack\'s pan-tilt head',
  requires : ['libtrack = ' + meson.project_version()],
  subdirs : [])

# A project that uses libtrack and libtrack-servo as a Meson subproject
# (scripts/check-install.sh links the source tree in as subprojects/libtrack
# and builds this).
project('libtrack-consumer', 'c', meson_version : '>= 1.0.0')
libtrack_dep = dependency('libtrack', fallback : ['libtrack', 'libtrack_dep'])
libtrack_servo_dep = dependency('libtrack-servo',
  fallback : ['libtrack', 'libtrack_servo_dep'])
executable('consumer', 'consumer.c', dependencies : libtrack_dep)
executable('consumer-servo', 'consumer-servo.c',
  dependencies : [libtrack_dep, libtrack_servo_dep])

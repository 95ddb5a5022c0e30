# A project that uses libtrack as a Meson subproject (scripts/check-install.sh
# links the source tree in as subprojects/libtrack and builds this).
project('libtrack-consumer', 'c', meson_version : '>= 1.0.0')
libtrack_dep = dependency('libtrack', fallback : ['libtrack', 'libtrack_dep'])
executable('consumer', 'consumer.c', dependencies : libtrack_dep)

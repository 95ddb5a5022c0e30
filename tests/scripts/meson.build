# The scripts themselves (suite scripts): every install list of
# scripts/deps.sh against a system with nothing installed (apt-get
# --simulate; it fetches package lists, and skips when no Debian mirror is
# reachable), and the move-into-place helpers of scripts/files.sh.  Left
# out of cross and sanitized builds, where they would only repeat.
if not meson.is_cross_build() and get_option('b_sanitize') == 'none'
  scripts_sh = find_program('sh')
  foreach name, script : {
      'deps-resolve' : 'check-deps.sh',
      'files' : 'check-files.sh',
    }
    test(name, scripts_sh, args : [files(script)],
      env : {'LT_SCRIPTS_TEST_DIR' : meson.current_build_dir()},
      suite : 'scripts', timeout : 600)
  endforeach
endif

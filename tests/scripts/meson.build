# The scripts themselves (suite scripts): every install list of
# scripts/deps.sh against a system with nothing installed (apt-get
# --simulate; it fetches package lists, and skips when no Debian mirror is
# reachable), the move-into-place helpers of scripts/files.sh, and
# bench/run's last step, bench/check-results.py (a Python script; no
# target of bench/ is built for it).  Left out of cross and sanitized
# builds, where they would only repeat.
if not meson.is_cross_build() and get_option('b_sanitize') == 'none'
  scripts_sh = find_program('sh')
  scripts_python = find_program('python3', required : false)
  if scripts_python.found()
    test('check-results', scripts_sh, args : [files('check-results.sh')],
      env : {'LT_SCRIPTS_TEST_DIR' : meson.current_build_dir(),
        'LT_PYTHON' : scripts_python.full_path(),
        'LT_CHECK_RESULTS' : meson.project_source_root() / 'bench'
          / 'check-results.py'},
      suite : 'scripts', timeout : 60)
  endif
  foreach name, script : {
      'deps-resolve' : 'check-deps.sh',
      'files' : 'check-files.sh',
    }
    test(name, scripts_sh, args : [files(script)],
      env : {'LT_SCRIPTS_TEST_DIR' : meson.current_build_dir()},
      suite : 'scripts', timeout : 600)
  endforeach
endif

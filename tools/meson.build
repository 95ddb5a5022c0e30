# The test fixtures and the offline tools: the synthetic data the tests and
# examples build on, the synthetic aerial scene and its CLI (scenegen), the
# evaluator (evaluate), the hovering camera (hover) and the paper's
# experiments.  Plain C and libm (the scene and experiments also libtrack,
# hover also libpng and libjpeg); -Dtools=disabled leaves them out, and with them the
# tests and the example that use them.  bench/ builds on them; nothing here
# builds on bench/.

# Deterministic test frames, for the tests and examples.
synth_lib = static_library('lt-synth', 'synth.c')
tools_inc = include_directories('.')

# The synthetic aerial traffic scene and its CLI (tools/scenegen): of
# libtrack only its default template size, no OpenCV (the main job's input
# clip, the tests, the evaluation).  No contracted multiply-adds, so the
# bytes do not depend on the target's FMA.  scene.c holds the
# configuration and the API, the model's parts are scene-*.c (private
# header scene-private.h).
scene_lib = static_library('lt-scene', 'scene.c', 'scene-num.c',
  'scene-road.c', 'scene-lots.c', 'scene-paint.c', 'scene-warp.c',
  c_args : cc.get_supported_arguments(['-ffp-contract=off']),
  dependencies : [libtrack_dep, m_dep])
scenegen_exe = executable('scenegen', 'scenegen.c',
  link_with : scene_lib,
  dependencies : [libtrack_dep, m_dep])

# Tracks against ground truth (tools/evaluate; the readers in
# eval-read.c and the measures in eval-measure.c, which the tests call
# directly).
eval_lib = static_library('lt-eval', 'eval-read.c', 'eval-measure.c',
  dependencies : m_dep)
evaluate_exe = executable('evaluate', 'evaluate.c',
  link_with : eval_lib,
  dependencies : m_dep)

# A hovering camera over a labelled aerial photograph (tools/hover): the
# geometry in plain C and libm (tests/test-hover.c), the CLI with libpng
# and libjpeg (scripts/deps.sh bench), built when both are found.
hover_lib = static_library('lt-hover', 'hover-geom.c', dependencies : m_dep)
hover_png_dep = dependency('libpng', required : false)
hover_jpeg_dep = dependency('libjpeg', required : false)
hover_cli = []
if hover_png_dep.found() and hover_jpeg_dep.found()
  hover_cli = [executable('hover', 'hover.c',
    link_with : hover_lib,
    dependencies : [hover_png_dep, hover_jpeg_dep, m_dep])]
endif

# The paper's experiments (figure 7's alpha sweep, the camera-motion and
# occlusion limits) on scene.c's clips, with libtrack, no OpenCV;
# tools/plot.py draws the PNGs.
experiments_exe = executable('experiments', 'experiments.c',
  c_args : ['-DEXP_PLOT_SCRIPT="@0@"'.format(
    meson.current_source_dir() / 'plot.py')],
  link_with : [scene_lib, eval_lib],
  dependencies : [libtrack_dep, m_dep])

# bench/fig13 draws its PNGs with the same script.
tools_plot_script = meson.current_source_dir() / 'plot.py'

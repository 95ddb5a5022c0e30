/* libtrack: the pan-tilt law that keeps a target near the image centre, and
 * the mapping from servo angles to RC pulse widths.
 *
 * The law is the paper's: take the error vector from the image centre to
 * the target; outside an N x N window around the centre, step the camera
 * towards the target by a fixed angle on each axis that is out:
 *     err_x < -N: pan left,   err_x > N: pan right,
 *     err_y < -N: tilt up,    err_y > N: tilt down,
 * so a target exactly N pixels from the centre does not move the camera.
 * Both axes may step in one update (a diagonal move).
 *
 * Conventions.  Image coordinates are pixel centres: x grows to the right,
 * y grows downwards, and the centre of a width x height frame is
 * ((width - 1) / 2, (height - 1) / 2), so that the first and last pixels of
 * a row are equally far from it.  err = target - centre.  Angles are in
 * degrees and follow the image axes: pan > 0 is to the right, tilt > 0 is
 * downwards, (0, 0) is the home position where each servo gets its neutral
 * pulse.  A positive error therefore always increases the angle.
 *
 * Angles are clamped to the mechanical limits of each axis and, further, to
 * the angles whose pulse lies within the servo's [min_us, max_us]: the
 * angle reported is always the one the servo is sent.  The pulse of a servo
 * at angle a is
 *     pulse = clamp(neutral_us + round(direction * a * us_per_degree),
 *                   min_us, max_us)
 * where round() rounds to the nearest unit (whole or quarter microsecond),
 * halves away from zero, i.e. away from the neutral pulse, so that +a and -a
 * give pulses mirrored about neutral.  No input (NaN, infinity, huge
 * values) can produce a pulse outside [min_us, max_us]: NaN is refused and
 * everything else is clamped.
 */
#ifndef LIBTRACK_LT_PANTILT_H
#define LIBTRACK_LT_PANTILT_H

#include <libtrack/lt-common.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LT_DEFAULT_PANTILT_STEP 5.0   /* degrees, the paper's step */

/* Defaults of a standard analogue hobby servo: 1500 us is its centre and
 * 1000..2000 us its nominal range everywhere; the travel over that range
 * differs between makes (roughly 90 to 120 degrees), so 10 us per degree
 * (+-50 degrees over the nominal range) is a middle value to calibrate
 * per servo.  Pulses outside 1000..2000 us are accepted by many servos but
 * may drive them into their end stops, so they are not the default. */
#define LT_DEFAULT_PANTILT_SERVO_NEUTRAL_US 1500
#define LT_DEFAULT_PANTILT_SERVO_US_PER_DEGREE 10.0
#define LT_DEFAULT_PANTILT_SERVO_MIN_US 1000
#define LT_DEFAULT_PANTILT_SERVO_MAX_US 2000

/* Default mechanical limits: what the default servos reach.  Pan +-50
 * degrees is the whole travel of the default pulse range (500 us either
 * side of neutral at 10 us per degree), so a default limit is never cut
 * short by the pulses without a word; tilt +-45 stays inside it, enough to
 * look from the horizon to well below the drone.  A head that turns
 * further needs its servos calibrated (pulse range, us per degree) along
 * with its limits; lt_pantilt_get_limits tells what a configuration
 * reaches. */
#define LT_DEFAULT_PANTILT_PAN_LIMIT 50.0
#define LT_DEFAULT_PANTILT_TILT_LIMIT 45.0

/* The longest pulse accepted in a configuration: one 20 ms frame of the
 * 50 Hz RC servo signal. */
#define LT_PANTILT_SERVO_MAX_PULSE_US 20000

/* One servo's mapping from angle to pulse width. */
typedef struct {
    int neutral_us;         /* pulse at angle 0, in [min_us, max_us] */
    double us_per_degree;   /* > 0 and finite */
    int direction;          /* +1: the pulse grows with the angle;
                               -1: it shrinks (a servo mounted reversed) */
    int min_us, max_us;     /* 1 <= min_us <= max_us <=
                               LT_PANTILT_SERVO_MAX_PULSE_US */
} lt_pantilt_servo;

/* The defaults above: 1500 us neutral, 10 us per degree, direction +1,
 * 1000..2000 us. */
LT_API void lt_pantilt_servo_init(lt_pantilt_servo *servo);

/* The pulse of servo at angle (degrees) in 1/units microsecond: units 1
 * gives microseconds, 4 quarter-microseconds (the Pololu Maestro's target
 * unit); 1 <= units <= 1000.  Computed with the formula above, with
 * neutral, min and max scaled by units; an infinite or huge angle gives
 * min or max.  Returns the pulse (> 0), or LT_ERROR_NULL, LT_ERROR_RANGE (a
 * NaN angle, an invalid servo configuration, units out of range). */
LT_API int lt_pantilt_servo_pulse(const lt_pantilt_servo *servo,
                                  double angle, int units);

/* Settings of a pan-tilt head.  Fill with lt_pantilt_config_init(), then
 * change. */
typedef struct {
    double deadband;       /* N: half the side of the window at the image
                              centre inside which the camera does not move,
                              in pixels, finite, 0 <= N <= 65536 */
    double step;           /* angle of one move, degrees, 0 < step <= 180 */
    double pan_min, pan_max;   /* mechanical limits, degrees, */
    double tilt_min, tilt_max; /* -180 <= min <= 0 <= max <= 180 */
    lt_pantilt_servo pan_servo, tilt_servo;
} lt_pantilt_config;

/* Defaults for a width x height frame: N = min(width, height) / 10, not
 * rounded (48 at 640 x 480, 108 at 1920 x 1080), a 5 degree step, pan
 * limits +-50 and tilt limits +-45 (LT_DEFAULT_PANTILT_*_LIMIT), default
 * servos (whose pulse range, at 10 us per degree, reaches +-50 degrees:
 * both limits are reached).
 * Why N = min / 10: a step moves the target in the image by the fraction
 * step / field-of-view of the frame's side; the window, 2N pixels wide,
 * must be wider than that, or the target jumps across the window and the
 * camera hunts back and forth.  With a 5 degree step, 2N = min / 5 is wide
 * enough for fields of view above 25 degrees across the shorter side (33
 * across the longer side of a 4:3 frame, 45 of a 16:9 one), which small
 * drone cameras (50 to 120 degrees) exceed with margin, while a target
 * still counts as centred only within the middle fifth of the frame.
 * A width or height below 1 counts as 1. */
LT_API void lt_pantilt_config_init(lt_pantilt_config *cfg, int width,
                                   int height);

/* Flags of a command. */
#define LT_PANTILT_PAN_MOVED 0x1u    /* the pan angle changed */
#define LT_PANTILT_TILT_MOVED 0x2u   /* the tilt angle changed */
#define LT_PANTILT_PAN_LIMITED 0x4u  /* the requested pan was cut short by
                                        a limit (possibly to no move) */
#define LT_PANTILT_TILT_LIMITED 0x8u /* the same for tilt */

/* What to send to the servos after an update. */
typedef struct {
    double err_x, err_y;    /* target - centre, pixels (0 if no target) */
    int pan_step;           /* -1 left, 0, +1 right: what the law asked */
    int tilt_step;          /* -1 up, 0, +1 down */
    double pan, tilt;       /* angles now, degrees */
    int pan_us, tilt_us;    /* their pulses, microseconds */
    int pan_qus, tilt_qus;  /* the same in quarter-microseconds */
    unsigned flags;         /* LT_PANTILT_* */
} lt_pantilt_command;

typedef struct lt_pantilt lt_pantilt;

/* Creates a head at home, (0, 0).  Returns 0, or LT_ERROR_NULL,
 * LT_ERROR_RANGE (a field out of its range, or NaN; the message names it),
 * LT_ERROR_NO_MEMORY. */
LT_API int lt_pantilt_new(const lt_pantilt_config *cfg, lt_pantilt **out);
LT_API void lt_pantilt_free(lt_pantilt *pt);

/* The settings in force (after lt_pantilt_set_deadband / _set_step). */
LT_API int lt_pantilt_get_config(const lt_pantilt *pt, lt_pantilt_config *cfg);

/* Change N or the step while running; the same ranges as in the config. */
LT_API int lt_pantilt_set_deadband(lt_pantilt *pt, double deadband);
LT_API int lt_pantilt_set_step(lt_pantilt *pt, double step);

/* Applies the law to a target at (target_x, target_y) in a width x height
 * frame (1..65536 on a side; the target inside it: 0 <= x <= width - 1,
 * 0 <= y <= height - 1) and fills *out.  Returns 1 if an angle changed (the
 * pulses must be sent), 0 if not, or a negative lt_error (nothing
 * changed). */
LT_API int lt_pantilt_update(lt_pantilt *pt, int width, int height,
                             double target_x, double target_y,
                             lt_pantilt_command *out);

/* Moves to (pan, tilt), clamped to the limits (infinities included; the
 * LIMITED flags say so); NaN gives LT_ERROR_RANGE.  out may be NULL.
 * Returns 1 if an angle changed, 0 if not. */
LT_API int lt_pantilt_set_angles(lt_pantilt *pt, double pan, double tilt,
                                 lt_pantilt_command *out);

/* The limits in force on each axis: the mechanical ones of the config
 * narrowed to the angles whose exact pulse lies within the servo's
 * [min_us, max_us] (for a servo with direction -1 the pulse range is
 * mirrored), degrees; each min <= 0 <= each max. */
typedef struct {
    double pan_min, pan_max;
    double tilt_min, tilt_max;
} lt_pantilt_limits;

/* Fills *out with pt's limits in force.  A limit of the config that the
 * servo cannot reach is one here that is nearer 0 than the config's
 * (compare them to warn about it).  Returns 0, or LT_ERROR_NULL. */
LT_API int lt_pantilt_get_limits(const lt_pantilt *pt,
                                 lt_pantilt_limits *out);

/* lt_pantilt_set_angles(pt, 0, 0, out). */
LT_API int lt_pantilt_home(lt_pantilt *pt, lt_pantilt_command *out);

/* The current angles and pulses, with no error, step or flags. */
LT_API int lt_pantilt_get_command(const lt_pantilt *pt,
                                  lt_pantilt_command *out);

#ifdef __cplusplus
}
#endif

#endif /* LIBTRACK_LT_PANTILT_H */

/* libtrack: the pan-tilt law and the angle-to-pulse mapping of its servos
 * (see lt-pantilt.h for the conventions). */
#include <math.h>
#include <stdlib.h>

#include "lt-private.h"

struct lt_pantilt {
    lt_pantilt_config cfg;
    /* The mechanical limits narrowed to what each servo's pulse range
     * reaches; both contain 0, since the neutral pulse is in range. */
    double pan_lo, pan_hi, tilt_lo, tilt_hi;
    double pan, tilt;
};

void
lt_pantilt_servo_init(lt_pantilt_servo *servo)
{
    if (!servo)
        return;
    servo->neutral_us = LT_DEFAULT_PANTILT_SERVO_NEUTRAL_US;
    servo->us_per_degree = LT_DEFAULT_PANTILT_SERVO_US_PER_DEGREE;
    servo->direction = 1;
    servo->min_us = LT_DEFAULT_PANTILT_SERVO_MIN_US;
    servo->max_us = LT_DEFAULT_PANTILT_SERVO_MAX_US;
}

void
lt_pantilt_config_init(lt_pantilt_config *cfg, int width, int height)
{
    int side;

    if (!cfg)
        return;
    side = width < height ? width : height;
    if (side < 1)
        side = 1;
    cfg->deadband = side / 10.0;
    cfg->step = LT_DEFAULT_PANTILT_STEP;
    cfg->pan_min = -LT_DEFAULT_PANTILT_PAN_LIMIT;
    cfg->pan_max = LT_DEFAULT_PANTILT_PAN_LIMIT;
    cfg->tilt_min = -LT_DEFAULT_PANTILT_TILT_LIMIT;
    cfg->tilt_max = LT_DEFAULT_PANTILT_TILT_LIMIT;
    lt_pantilt_servo_init(&cfg->pan_servo);
    lt_pantilt_servo_init(&cfg->tilt_servo);
}

/* what names the servo in messages ("servo", "pan_servo", ...). */
static int
check_servo(const char *fn, const char *what, const lt_pantilt_servo *s)
{
    if (!s)
        return lt_fail(LT_ERROR_NULL, "%s: %s is NULL", fn, what);
    if (s->min_us < 1 || s->min_us > LT_PANTILT_SERVO_MAX_PULSE_US)
        return lt_fail(LT_ERROR_RANGE, "%s: %s.min_us %d is outside 1..%d",
                       fn, what, s->min_us, LT_PANTILT_SERVO_MAX_PULSE_US);
    if (s->max_us < s->min_us || s->max_us > LT_PANTILT_SERVO_MAX_PULSE_US)
        return lt_fail(LT_ERROR_RANGE, "%s: %s.max_us %d is outside "
                       "min_us..%d (%d..%d)", fn, what, s->max_us,
                       LT_PANTILT_SERVO_MAX_PULSE_US, s->min_us,
                       LT_PANTILT_SERVO_MAX_PULSE_US);
    if (s->neutral_us < s->min_us || s->neutral_us > s->max_us)
        return lt_fail(LT_ERROR_RANGE, "%s: %s.neutral_us %d is outside "
                       "min_us..max_us (%d..%d)", fn, what, s->neutral_us,
                       s->min_us, s->max_us);
    /* Written so that NaN fails too. */
    if (!(s->us_per_degree > 0.0 && isfinite(s->us_per_degree)))
        return lt_fail(LT_ERROR_RANGE, "%s: %s.us_per_degree %g must be "
                       "positive and finite", fn, what, s->us_per_degree);
    if (s->direction != 1 && s->direction != -1)
        return lt_fail(LT_ERROR_RANGE, "%s: %s.direction %d must be +1 or -1",
                       fn, what, s->direction);
    return LT_OK;
}

/* The pulse in 1/units us of a valid servo at a non-NaN angle.  The
 * clamp is done in double, before any conversion to int, so that an
 * infinite or huge product lands on a bound; it is written so that a NaN
 * would land on min too. */
static int
servo_pulse(const lt_pantilt_servo *s, double angle, int units)
{
    double lo = (double)s->min_us * units, hi = (double)s->max_us * units;
    double v = (double)s->neutral_us * units +
               round((double)s->direction * angle * s->us_per_degree * units);

    if (!(v >= lo))
        v = lo;
    if (v > hi)
        v = hi;
    return (int)v;
}

int
lt_pantilt_servo_pulse(const lt_pantilt_servo *servo, double angle,
                       int units)
{
    int ret = check_servo(__func__, "servo", servo);

    if (ret < 0)
        return ret;
    if (isnan(angle))
        return lt_fail(LT_ERROR_RANGE, "lt_pantilt_servo_pulse: angle is "
                       "NaN");
    if (units < 1 || units > 1000)
        return lt_fail(LT_ERROR_RANGE, "lt_pantilt_servo_pulse: units %d is "
                       "outside 1..1000", units);
    return servo_pulse(servo, angle, units);
}

/* The angles whose exact pulse lies within [min_us, max_us]. */
static void
servo_reach(const lt_pantilt_servo *s, double *lo, double *hi)
{
    double below = (s->min_us - s->neutral_us) / s->us_per_degree;
    double above = (s->max_us - s->neutral_us) / s->us_per_degree;

    if (s->direction > 0) {
        *lo = below;
        *hi = above;
    } else {
        *lo = -above;
        *hi = -below;
    }
}

static int
check_limits(const char *fn, const char *lo_name, double lo,
             const char *hi_name, double hi)
{
    if (!(lo >= -180.0 && lo <= 0.0))
        return lt_fail(LT_ERROR_RANGE, "%s: %s %g is outside -180..0", fn,
                       lo_name, lo);
    if (!(hi >= 0.0 && hi <= 180.0))
        return lt_fail(LT_ERROR_RANGE, "%s: %s %g is outside 0..180", fn,
                       hi_name, hi);
    return LT_OK;
}

static int
check_deadband(const char *fn, double deadband)
{
    if (!(deadband >= 0.0 && deadband <= 65536.0))
        return lt_fail(LT_ERROR_RANGE, "%s: deadband %g is outside 0..65536",
                       fn, deadband);
    return LT_OK;
}

static int
check_step(const char *fn, double step)
{
    if (!(step > 0.0 && step <= 180.0))
        return lt_fail(LT_ERROR_RANGE, "%s: step %g is outside (0, 180]", fn,
                       step);
    return LT_OK;
}

int
lt_pantilt_new(const lt_pantilt_config *cfg, lt_pantilt **out)
{
    lt_pantilt *pt;
    double lo, hi;
    int ret;

    if (!out)
        return lt_fail(LT_ERROR_NULL, "lt_pantilt_new: out is NULL");
    *out = NULL;
    if (!cfg)
        return lt_fail(LT_ERROR_NULL, "lt_pantilt_new: cfg is NULL");
    if ((ret = check_deadband(__func__, cfg->deadband)) < 0 ||
        (ret = check_step(__func__, cfg->step)) < 0 ||
        (ret = check_limits(__func__, "pan_min", cfg->pan_min, "pan_max",
                            cfg->pan_max)) < 0 ||
        (ret = check_limits(__func__, "tilt_min", cfg->tilt_min, "tilt_max",
                            cfg->tilt_max)) < 0 ||
        (ret = check_servo(__func__, "pan_servo", &cfg->pan_servo)) < 0 ||
        (ret = check_servo(__func__, "tilt_servo", &cfg->tilt_servo)) < 0)
        return ret;

    pt = calloc(1, sizeof *pt);
    if (!pt)
        return lt_fail(LT_ERROR_NO_MEMORY, "lt_pantilt_new: out of memory");
    pt->cfg = *cfg;
    servo_reach(&cfg->pan_servo, &lo, &hi);
    pt->pan_lo = fmax(cfg->pan_min, lo);
    pt->pan_hi = fmin(cfg->pan_max, hi);
    servo_reach(&cfg->tilt_servo, &lo, &hi);
    pt->tilt_lo = fmax(cfg->tilt_min, lo);
    pt->tilt_hi = fmin(cfg->tilt_max, hi);
    pt->pan = 0.0;
    pt->tilt = 0.0;
    *out = pt;
    return LT_OK;
}

void
lt_pantilt_free(lt_pantilt *pt)
{
    free(pt);
}

int
lt_pantilt_get_config(const lt_pantilt *pt, lt_pantilt_config *cfg)
{
    if (!pt)
        return lt_fail(LT_ERROR_NULL, "lt_pantilt_get_config: pt is NULL");
    if (!cfg)
        return lt_fail(LT_ERROR_NULL, "lt_pantilt_get_config: cfg is NULL");
    *cfg = pt->cfg;
    return LT_OK;
}

int
lt_pantilt_get_limits(const lt_pantilt *pt, lt_pantilt_limits *out)
{
    if (!pt)
        return lt_fail(LT_ERROR_NULL, "lt_pantilt_get_limits: pt is NULL");
    if (!out)
        return lt_fail(LT_ERROR_NULL, "lt_pantilt_get_limits: out is NULL");
    out->pan_min = pt->pan_lo;
    out->pan_max = pt->pan_hi;
    out->tilt_min = pt->tilt_lo;
    out->tilt_max = pt->tilt_hi;
    return LT_OK;
}

int
lt_pantilt_set_deadband(lt_pantilt *pt, double deadband)
{
    int ret;

    if (!pt)
        return lt_fail(LT_ERROR_NULL, "lt_pantilt_set_deadband: pt is NULL");
    if ((ret = check_deadband(__func__, deadband)) < 0)
        return ret;
    pt->cfg.deadband = deadband;
    return LT_OK;
}

int
lt_pantilt_set_step(lt_pantilt *pt, double step)
{
    int ret;

    if (!pt)
        return lt_fail(LT_ERROR_NULL, "lt_pantilt_set_step: pt is NULL");
    if ((ret = check_step(__func__, step)) < 0)
        return ret;
    pt->cfg.step = step;
    return LT_OK;
}

/* v clamped to [lo, hi]; *cut tells whether it had to be.  v is not NaN. */
static double
clamp_angle(double v, double lo, double hi, bool *cut)
{
    *cut = v < lo || v > hi;
    return v < lo ? lo : v > hi ? hi : v;
}

static void
fill_command(const lt_pantilt *pt, lt_pantilt_command *out)
{
    out->pan = pt->pan;
    out->tilt = pt->tilt;
    out->pan_us = servo_pulse(&pt->cfg.pan_servo, pt->pan, 1);
    out->tilt_us = servo_pulse(&pt->cfg.tilt_servo, pt->tilt, 1);
    out->pan_qus = servo_pulse(&pt->cfg.pan_servo, pt->pan, 4);
    out->tilt_qus = servo_pulse(&pt->cfg.tilt_servo, pt->tilt, 4);
}

/* Moves to (pan, tilt), neither NaN, and records what happened in *cmd. */
static int
move_to(lt_pantilt *pt, double pan, double tilt, lt_pantilt_command *cmd)
{
    bool pan_cut, tilt_cut;

    pan = clamp_angle(pan, pt->pan_lo, pt->pan_hi, &pan_cut);
    tilt = clamp_angle(tilt, pt->tilt_lo, pt->tilt_hi, &tilt_cut);
    cmd->flags = (pan_cut ? LT_PANTILT_PAN_LIMITED : 0u) |
                 (tilt_cut ? LT_PANTILT_TILT_LIMITED : 0u) |
                 (pan != pt->pan ? LT_PANTILT_PAN_MOVED : 0u) |
                 (tilt != pt->tilt ? LT_PANTILT_TILT_MOVED : 0u);
    pt->pan = pan;
    pt->tilt = tilt;
    fill_command(pt, cmd);
    return (cmd->flags & (LT_PANTILT_PAN_MOVED | LT_PANTILT_TILT_MOVED)) ? 1
                                                                         : 0;
}

/* -1, 0 or +1: the law on one axis. */
static int
axis_step(double err, double deadband)
{
    return err < -deadband ? -1 : err > deadband ? 1 : 0;
}

int
lt_pantilt_update(lt_pantilt *pt, int width, int height, double target_x,
                  double target_y, lt_pantilt_command *out)
{
    lt_pantilt_command cmd;
    int ret;

    if (!pt)
        return lt_fail(LT_ERROR_NULL, "lt_pantilt_update: pt is NULL");
    if (!out)
        return lt_fail(LT_ERROR_NULL, "lt_pantilt_update: out is NULL");
    if (width < 1 || height < 1 || width > 65536 || height > 65536)
        return lt_fail(LT_ERROR_SIZE, "lt_pantilt_update: frame %dx%d is "
                       "outside 1x1..65536x65536", width, height);
    /* Written so that NaN fails too. */
    if (!(target_x >= 0.0 && target_x <= width - 1))
        return lt_fail(LT_ERROR_RANGE, "lt_pantilt_update: target_x %g is "
                       "outside 0..%d", target_x, width - 1);
    if (!(target_y >= 0.0 && target_y <= height - 1))
        return lt_fail(LT_ERROR_RANGE, "lt_pantilt_update: target_y %g is "
                       "outside 0..%d", target_y, height - 1);

    cmd.err_x = target_x - (width - 1) / 2.0;
    cmd.err_y = target_y - (height - 1) / 2.0;
    cmd.pan_step = axis_step(cmd.err_x, pt->cfg.deadband);
    cmd.tilt_step = axis_step(cmd.err_y, pt->cfg.deadband);
    ret = move_to(pt, pt->pan + cmd.pan_step * pt->cfg.step,
                  pt->tilt + cmd.tilt_step * pt->cfg.step, &cmd);
    *out = cmd;
    return ret;
}

int
lt_pantilt_set_angles(lt_pantilt *pt, double pan, double tilt,
                      lt_pantilt_command *out)
{
    lt_pantilt_command cmd = { 0 };
    int ret;

    if (!pt)
        return lt_fail(LT_ERROR_NULL, "lt_pantilt_set_angles: pt is NULL");
    if (isnan(pan))
        return lt_fail(LT_ERROR_RANGE, "lt_pantilt_set_angles: pan is NaN");
    if (isnan(tilt))
        return lt_fail(LT_ERROR_RANGE, "lt_pantilt_set_angles: tilt is NaN");
    ret = move_to(pt, pan, tilt, &cmd);
    if (out)
        *out = cmd;
    return ret;
}

int
lt_pantilt_home(lt_pantilt *pt, lt_pantilt_command *out)
{
    if (!pt)
        return lt_fail(LT_ERROR_NULL, "lt_pantilt_home: pt is NULL");
    return lt_pantilt_set_angles(pt, 0.0, 0.0, out);
}

int
lt_pantilt_get_command(const lt_pantilt *pt, lt_pantilt_command *out)
{
    lt_pantilt_command cmd = { 0 };

    if (!pt)
        return lt_fail(LT_ERROR_NULL, "lt_pantilt_get_command: pt is NULL");
    if (!out)
        return lt_fail(LT_ERROR_NULL, "lt_pantilt_get_command: out is NULL");
    fill_command(pt, &cmd);
    *out = cmd;
    return LT_OK;
}

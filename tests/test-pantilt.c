/* Tests of the pan-tilt law: the dead-band, the four directions and the
 * diagonal, limits, the angle-to-pulse mapping (direction, rounding,
 * clamping), a property check that no pulse ever leaves its range, and
 * every argument check. */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>

#include "lt-test.h"

/* math.h gives float constants; these tests pass doubles. */
#define DNAN ((double)NAN)
#define DINF ((double)INFINITY)

/* The last error message names what it should. */
#define assert_error_names(text) \
    assert_true(strstr(lt_last_error(), (text)) != NULL)

static void
assert_servo_equal(const lt_pantilt_servo *a, const lt_pantilt_servo *b)
{
    assert_int_equal(a->neutral_us, b->neutral_us);
    assert_true(a->us_per_degree == b->us_per_degree);
    assert_int_equal(a->direction, b->direction);
    assert_int_equal(a->min_us, b->min_us);
    assert_int_equal(a->max_us, b->max_us);
}

static void
assert_config_equal(const lt_pantilt_config *a, const lt_pantilt_config *b)
{
    assert_true(a->deadband == b->deadband);
    assert_true(a->step == b->step);
    assert_true(a->pan_min == b->pan_min && a->pan_max == b->pan_max);
    assert_true(a->tilt_min == b->tilt_min && a->tilt_max == b->tilt_max);
    assert_servo_equal(&a->pan_servo, &b->pan_servo);
    assert_servo_equal(&a->tilt_servo, &b->tilt_servo);
}

static lt_pantilt *
new_head(const lt_pantilt_config *cfg)
{
    lt_pantilt *pt = NULL;

    assert_int_equal(lt_pantilt_new(cfg, &pt), LT_OK);
    assert_non_null(pt);
    return pt;
}

static void
test_defaults(void **state)
{
    lt_pantilt_config cfg;
    lt_pantilt_command cmd;
    lt_pantilt_servo servo;
    lt_pantilt *pt;

    (void)state;
    lt_pantilt_config_init(&cfg, 640, 480);
    assert_true(cfg.deadband == 48.0);
    assert_true(cfg.step == 5.0);
    assert_true(cfg.pan_min == -50.0 && cfg.pan_max == 50.0);
    assert_true(cfg.tilt_min == -45.0 && cfg.tilt_max == 45.0);
    assert_int_equal(cfg.pan_servo.neutral_us, 1500);
    assert_true(cfg.pan_servo.us_per_degree == 10.0);
    assert_int_equal(cfg.pan_servo.direction, 1);
    assert_int_equal(cfg.pan_servo.min_us, 1000);
    assert_int_equal(cfg.pan_servo.max_us, 2000);
    assert_servo_equal(&cfg.pan_servo, &cfg.tilt_servo);
    lt_pantilt_servo_init(&servo);
    assert_servo_equal(&servo, &cfg.pan_servo);

    lt_pantilt_config_init(&cfg, 1920, 1080);
    assert_true(cfg.deadband == 108.0);
    lt_pantilt_config_init(&cfg, 15, 0);    /* sizes below 1 count as 1 */
    assert_true(cfg.deadband == 0.1);
    lt_pantilt_config_init(NULL, 640, 480); /* must not crash */
    lt_pantilt_servo_init(NULL);

    /* A new head is at home, with neutral pulses. */
    lt_pantilt_config_init(&cfg, 640, 480);
    pt = new_head(&cfg);
    assert_int_equal(lt_pantilt_get_command(pt, &cmd), LT_OK);
    assert_true(cmd.pan == 0.0 && cmd.tilt == 0.0);
    assert_int_equal(cmd.pan_us, 1500);
    assert_int_equal(cmd.tilt_us, 1500);
    assert_int_equal(cmd.pan_qus, 6000);
    assert_int_equal(cmd.tilt_qus, 6000);
    assert_int_equal(cmd.flags, 0);
    assert_int_equal(cmd.pan_step, 0);
    assert_true(cmd.err_x == 0.0 && cmd.err_y == 0.0);
    lt_pantilt_free(pt);
    lt_pantilt_free(NULL);
}

static void
test_deadband_edges(void **state)
{
    lt_pantilt_config cfg;
    lt_pantilt_command cmd;
    lt_pantilt *pt;

    (void)state;
    /* 641 x 481: the centre is the pixel (320, 240). */
    lt_pantilt_config_init(&cfg, 641, 481);
    cfg.deadband = 10.0;
    pt = new_head(&cfg);

    /* Exactly N away on either side, on either axis: no move. */
    assert_int_equal(lt_pantilt_update(pt, 641, 481, 330, 240, &cmd), 0);
    assert_true(cmd.err_x == 10.0 && cmd.err_y == 0.0);
    assert_int_equal(cmd.pan_step, 0);
    assert_int_equal(cmd.tilt_step, 0);
    assert_int_equal(cmd.flags, 0);
    assert_true(cmd.pan == 0.0 && cmd.tilt == 0.0);
    assert_int_equal(cmd.pan_us, 1500);
    assert_int_equal(lt_pantilt_update(pt, 641, 481, 310, 240, &cmd), 0);
    assert_true(cmd.err_x == -10.0);
    assert_int_equal(lt_pantilt_update(pt, 641, 481, 320, 250, &cmd), 0);
    assert_true(cmd.err_y == 10.0);
    assert_int_equal(lt_pantilt_update(pt, 641, 481, 320, 230, &cmd), 0);
    assert_int_equal(lt_pantilt_update(pt, 641, 481, 330, 250, &cmd), 0);
    assert_int_equal(lt_pantilt_update(pt, 641, 481, 310, 230, &cmd), 0);

    /* Just past N: a move. */
    assert_int_equal(lt_pantilt_update(pt, 641, 481, 330.001, 240, &cmd), 1);
    assert_int_equal(cmd.pan_step, 1);
    assert_true(cmd.pan == 5.0);
    assert_int_equal(lt_pantilt_update(pt, 641, 481, 309.999, 240, &cmd), 1);
    assert_int_equal(cmd.pan_step, -1);
    assert_true(cmd.pan == 0.0);

    /* An even width: the centre is 319.5, so N = 10 reaches 329.5. */
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 329.5, 249.5, &cmd), 0);
    assert_true(cmd.err_x == 10.0 && cmd.err_y == 10.0);
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 309.5, 229.5, &cmd), 0);
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 330, 240, &cmd), 1);
    assert_true(cmd.err_x == 10.5 && cmd.err_y == 0.5);
    assert_int_equal(cmd.flags, LT_PANTILT_PAN_MOVED);

    /* N = 0: only the exact centre holds still. */
    assert_int_equal(lt_pantilt_set_deadband(pt, 0.0), LT_OK);
    assert_int_equal(lt_pantilt_home(pt, NULL), 1);
    assert_int_equal(lt_pantilt_update(pt, 641, 481, 320, 240, &cmd), 0);
    assert_int_equal(lt_pantilt_update(pt, 641, 481, 320, 241, &cmd), 1);
    assert_int_equal(cmd.tilt_step, 1);
    lt_pantilt_free(pt);
}

static void
test_directions(void **state)
{
    static const struct {
        double x, y;
        int pan_step, tilt_step;
        double pan, tilt;
        int pan_us, tilt_us, pan_qus, tilt_qus;
        unsigned flags;
    } cases[] = {
        /* right, left, down, up, then the four diagonals */
        { 639, 239.5, 1, 0, 5, 0, 1550, 1500, 6200, 6000,
          LT_PANTILT_PAN_MOVED },
        { 0, 239.5, -1, 0, -5, 0, 1450, 1500, 5800, 6000,
          LT_PANTILT_PAN_MOVED },
        { 319.5, 479, 0, 1, 0, 5, 1500, 1550, 6000, 6200,
          LT_PANTILT_TILT_MOVED },
        { 319.5, 0, 0, -1, 0, -5, 1500, 1450, 6000, 5800,
          LT_PANTILT_TILT_MOVED },
        { 600, 400, 1, 1, 5, 5, 1550, 1550, 6200, 6200,
          LT_PANTILT_PAN_MOVED | LT_PANTILT_TILT_MOVED },
        { 10, 400, -1, 1, -5, 5, 1450, 1550, 5800, 6200,
          LT_PANTILT_PAN_MOVED | LT_PANTILT_TILT_MOVED },
        { 600, 10, 1, -1, 5, -5, 1550, 1450, 6200, 5800,
          LT_PANTILT_PAN_MOVED | LT_PANTILT_TILT_MOVED },
        { 10, 10, -1, -1, -5, -5, 1450, 1450, 5800, 5800,
          LT_PANTILT_PAN_MOVED | LT_PANTILT_TILT_MOVED },
    };
    lt_pantilt_config cfg;
    lt_pantilt_command cmd;
    lt_pantilt *pt;

    (void)state;
    lt_pantilt_config_init(&cfg, 640, 480);
    pt = new_head(&cfg);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        assert_int_equal(lt_pantilt_home(pt, NULL), 0);
        assert_int_equal(lt_pantilt_update(pt, 640, 480, cases[i].x,
                                           cases[i].y, &cmd), 1);
        assert_true(cmd.err_x == cases[i].x - 319.5);
        assert_true(cmd.err_y == cases[i].y - 239.5);
        assert_int_equal(cmd.pan_step, cases[i].pan_step);
        assert_int_equal(cmd.tilt_step, cases[i].tilt_step);
        assert_true(cmd.pan == cases[i].pan);
        assert_true(cmd.tilt == cases[i].tilt);
        assert_int_equal(cmd.pan_us, cases[i].pan_us);
        assert_int_equal(cmd.tilt_us, cases[i].tilt_us);
        assert_int_equal(cmd.pan_qus, cases[i].pan_qus);
        assert_int_equal(cmd.tilt_qus, cases[i].tilt_qus);
        assert_int_equal(cmd.flags, cases[i].flags);
        /* home again: back to neutral, reported as a move. */
        assert_int_equal(lt_pantilt_home(pt, &cmd), 1);
        assert_int_equal(cmd.pan_us, 1500);
        assert_int_equal(cmd.tilt_us, 1500);
    }

    /* Steps accumulate. */
    for (int k = 1; k <= 3; k++) {
        assert_int_equal(lt_pantilt_update(pt, 640, 480, 639, 0, &cmd), 1);
        assert_true(cmd.pan == 5.0 * k && cmd.tilt == -5.0 * k);
        assert_int_equal(cmd.pan_us, 1500 + 50 * k);
        assert_int_equal(cmd.tilt_us, 1500 - 50 * k);
    }
    lt_pantilt_free(pt);
}

static void
test_limits(void **state)
{
    lt_pantilt_config cfg;
    lt_pantilt_command cmd;
    lt_pantilt *pt;

    (void)state;
    /* Defaults: pan +-50, all that 1000..2000 us at 10 us per degree
     * reach; tilt +-45. */
    lt_pantilt_config_init(&cfg, 640, 480);
    pt = new_head(&cfg);
    for (int k = 1; k <= 10; k++) {
        assert_int_equal(lt_pantilt_update(pt, 640, 480, 639, 479, &cmd), 1);
        assert_true(cmd.pan == 5.0 * k);
        assert_true(cmd.tilt == (k <= 9 ? 5.0 * k : 45.0));
        assert_int_equal(cmd.flags,
                         LT_PANTILT_PAN_MOVED |
                         (k <= 9 ? LT_PANTILT_TILT_MOVED
                                 : LT_PANTILT_TILT_LIMITED));
    }
    assert_int_equal(cmd.pan_us, 2000);
    assert_int_equal(cmd.tilt_us, 1950);
    /* At both limits: the law asks, nothing moves, 0 is returned. */
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 639, 479, &cmd), 0);
    assert_int_equal(cmd.pan_step, 1);
    assert_int_equal(cmd.tilt_step, 1);
    assert_int_equal(cmd.flags,
                     LT_PANTILT_PAN_LIMITED | LT_PANTILT_TILT_LIMITED);
    assert_true(cmd.pan == 50.0 && cmd.tilt == 45.0);
    assert_int_equal(cmd.pan_us, 2000);
    assert_int_equal(cmd.pan_qus, 8000);
    assert_int_equal(cmd.tilt_qus, 7800);
    /* Back the other way, the limit flags clear. */
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 0, 0, &cmd), 1);
    assert_true(cmd.pan == 45.0 && cmd.tilt == 40.0);
    assert_int_equal(cmd.flags,
                     LT_PANTILT_PAN_MOVED | LT_PANTILT_TILT_MOVED);

    /* set_angles clamps, infinities included. */
    assert_int_equal(lt_pantilt_set_angles(pt, -DINF, DINF, &cmd), 1);
    assert_true(cmd.pan == -50.0 && cmd.tilt == 45.0);
    assert_int_equal(cmd.flags, LT_PANTILT_PAN_MOVED | LT_PANTILT_PAN_LIMITED |
                     LT_PANTILT_TILT_MOVED | LT_PANTILT_TILT_LIMITED);
    assert_int_equal(cmd.pan_us, 1000);
    assert_int_equal(cmd.tilt_us, 1950);
    assert_int_equal(lt_pantilt_set_angles(pt, 1e308, -1e308, &cmd), 1);
    assert_true(cmd.pan == 50.0 && cmd.tilt == -45.0);
    assert_int_equal(lt_pantilt_set_angles(pt, 12.25, -3.5, &cmd), 1);
    assert_true(cmd.pan == 12.25 && cmd.tilt == -3.5);
    assert_int_equal(cmd.flags,
                     LT_PANTILT_PAN_MOVED | LT_PANTILT_TILT_MOVED);
    assert_int_equal(cmd.pan_us, 1623);  /* 122.5 rounds away from 0 */
    assert_int_equal(cmd.pan_qus, 6490);
    assert_int_equal(cmd.tilt_us, 1465);
    assert_int_equal(lt_pantilt_set_angles(pt, 12.25, -3.5, NULL), 0);
    lt_pantilt_free(pt);

    /* Narrower mechanical limits and a step that does not divide them:
     * the last step is cut short. */
    lt_pantilt_config_init(&cfg, 640, 480);
    cfg.pan_max = 12.0;
    cfg.tilt_min = 0.0;
    pt = new_head(&cfg);
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 639, 0, &cmd), 1);
    assert_true(cmd.pan == 5.0 && cmd.tilt == 0.0);
    assert_int_equal(cmd.flags,
                     LT_PANTILT_PAN_MOVED | LT_PANTILT_TILT_LIMITED);
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 639, 0, &cmd), 1);
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 639, 0, &cmd), 1);
    assert_true(cmd.pan == 12.0);
    assert_int_equal(cmd.flags, LT_PANTILT_PAN_MOVED |
                     LT_PANTILT_PAN_LIMITED | LT_PANTILT_TILT_LIMITED);
    assert_int_equal(cmd.pan_us, 1620);
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 639, 0, &cmd), 0);
    lt_pantilt_free(pt);

    /* A locked axis (min = max = 0) never moves. */
    lt_pantilt_config_init(&cfg, 640, 480);
    cfg.tilt_min = cfg.tilt_max = 0.0;
    pt = new_head(&cfg);
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 319.5, 479, &cmd), 0);
    assert_int_equal(cmd.flags, LT_PANTILT_TILT_LIMITED);
    assert_int_equal(cmd.tilt_us, 1500);
    lt_pantilt_free(pt);

    /* The pulse range limits the angle on a reversed servo too: neutral
     * 1200 in 1000..2000 at 10 us per degree, reversed, reaches -80..+20
     * (of mechanical limits +-90). */
    lt_pantilt_config_init(&cfg, 640, 480);
    cfg.pan_min = -90.0;
    cfg.pan_max = 90.0;
    cfg.pan_servo.neutral_us = 1200;
    cfg.pan_servo.direction = -1;
    cfg.step = 30.0;
    pt = new_head(&cfg);
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 639, 239.5, &cmd), 1);
    assert_true(cmd.pan == 20.0);
    assert_int_equal(cmd.flags, LT_PANTILT_PAN_MOVED | LT_PANTILT_PAN_LIMITED);
    assert_int_equal(cmd.pan_us, 1000);
    assert_int_equal(lt_pantilt_set_angles(pt, -1000.0, 0.0, &cmd), 1);
    assert_true(cmd.pan == -80.0);
    assert_int_equal(cmd.pan_us, 2000);
    lt_pantilt_free(pt);
}

/* The limits in force: the mechanical ones narrowed to what the pulse
 * range reaches, exactly, and they are where the head stops. */
static void
test_reachable_limits(void **state)
{
    static const struct {
        double pan_min, pan_max, tilt_min, tilt_max;
        int direction, neutral;
        double us_per_degree;
        double want[4];
    } cases[] = {
        /* The defaults are reached. */
        { -50, 50, -45, 45, 1, 1500, 10.0, { -50, 50, -45, 45 } },
        /* The old default pan limit, 90: cut at 50. */
        { -90, 90, -45, 45, 1, 1500, 10.0, { -50, 50, -45, 45 } },
        /* Reversed, off-centre neutral: 1200 - 10 a, 1000..2000 us. */
        { -50, 50, -45, 45, -1, 1200, 10.0, { -50, 20, -45, 45 } },
        { -180, 180, -180, 180, -1, 1200, 10.0, { -80, 20, -50, 50 } },
        /* Fewer us per degree reach further. */
        { -90, 90, -60, 30, 1, 1500, 5.0, { -90, 90, -60, 30 } },
        { -180, 180, -180, 180, 1, 1500, 4.0, { -125, 125, -125, 125 } },
    };

    (void)state;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        lt_pantilt_config cfg;
        lt_pantilt_limits lim;
        lt_pantilt_command cmd;
        lt_pantilt *pt;

        lt_pantilt_config_init(&cfg, 640, 480);
        cfg.pan_min = cases[i].pan_min;
        cfg.pan_max = cases[i].pan_max;
        cfg.tilt_min = cases[i].tilt_min;
        cfg.tilt_max = cases[i].tilt_max;
        cfg.pan_servo.direction = cases[i].direction;
        cfg.pan_servo.neutral_us = cases[i].neutral;
        cfg.pan_servo.us_per_degree = cases[i].us_per_degree;
        cfg.tilt_servo.us_per_degree = cases[i].us_per_degree;
        pt = new_head(&cfg);
        assert_int_equal(lt_pantilt_get_limits(pt, &lim), LT_OK);
        assert_true(lim.pan_min == cases[i].want[0]);
        assert_true(lim.pan_max == cases[i].want[1]);
        assert_true(lim.tilt_min == cases[i].want[2]);
        assert_true(lim.tilt_max == cases[i].want[3]);
        lt_pantilt_set_angles(pt, INFINITY, -INFINITY, &cmd);
        assert_true(cmd.pan == lim.pan_max && cmd.tilt == lim.tilt_min);
        lt_pantilt_set_angles(pt, -INFINITY, INFINITY, &cmd);
        assert_true(cmd.pan == lim.pan_min && cmd.tilt == lim.tilt_max);
        lt_pantilt_free(pt);
    }
    assert_int_equal(lt_pantilt_get_limits(NULL, NULL), LT_ERROR_NULL);
    assert_non_null(strstr(lt_last_error(), "pt is NULL"));
}

static void
test_servo_pulse(void **state)
{
    lt_pantilt_servo s;

    (void)state;
    lt_pantilt_servo_init(&s);
    assert_int_equal(lt_pantilt_servo_pulse(&s, 0.0, 1), 1500);
    assert_int_equal(lt_pantilt_servo_pulse(&s, 10.0, 1), 1600);
    assert_int_equal(lt_pantilt_servo_pulse(&s, -10.0, 1), 1400);
    assert_int_equal(lt_pantilt_servo_pulse(&s, 10.0, 4), 6400);
    assert_int_equal(lt_pantilt_servo_pulse(&s, 50.0, 1), 2000);
    assert_int_equal(lt_pantilt_servo_pulse(&s, -50.0, 1), 1000);
    /* Clamping: beyond the range, huge, infinite. */
    assert_int_equal(lt_pantilt_servo_pulse(&s, 50.1, 1), 2000);
    assert_int_equal(lt_pantilt_servo_pulse(&s, -51.0, 4), 4000);
    assert_int_equal(lt_pantilt_servo_pulse(&s, 1e308, 1), 2000);
    assert_int_equal(lt_pantilt_servo_pulse(&s, -1e308, 1000), 1000000);
    assert_int_equal(lt_pantilt_servo_pulse(&s, DINF, 1), 2000);
    assert_int_equal(lt_pantilt_servo_pulse(&s, -DINF, 4), 4000);
    assert_int_equal(lt_pantilt_servo_pulse(&s, DBL_MAX, 1000), 2000000);

    /* Reversed. */
    s.direction = -1;
    assert_int_equal(lt_pantilt_servo_pulse(&s, 10.0, 1), 1400);
    assert_int_equal(lt_pantilt_servo_pulse(&s, -10.0, 1), 1600);
    assert_int_equal(lt_pantilt_servo_pulse(&s, DINF, 1), 1000);

    /* Rounding to the nearest unit, halves away from neutral (values
     * exact in binary). */
    s.direction = 1;
    s.us_per_degree = 2.0;
    assert_int_equal(lt_pantilt_servo_pulse(&s, 0.25, 1), 1501); /* +0.5 us */
    assert_int_equal(lt_pantilt_servo_pulse(&s, -0.25, 1), 1499); /* -0.5 us */
    assert_int_equal(lt_pantilt_servo_pulse(&s, 0.125, 1), 1500); /* +0.25 us */
    assert_int_equal(lt_pantilt_servo_pulse(&s, 0.375, 1), 1501); /* +0.75 us */
    assert_int_equal(lt_pantilt_servo_pulse(&s, -0.375, 1), 1499);
    assert_int_equal(lt_pantilt_servo_pulse(&s, 0.125, 4), 6001); /* +1 q */
    assert_int_equal(lt_pantilt_servo_pulse(&s, 0.0625, 4), 6001); /* +0.5 q */
    assert_int_equal(lt_pantilt_servo_pulse(&s, -0.0625, 4), 5999);
    assert_int_equal(lt_pantilt_servo_pulse(&s, 0.03125, 4), 6000); /* +0.25 q */
    assert_int_equal(lt_pantilt_servo_pulse(&s, 0.0625, 1), 1500);
    s.direction = -1;
    assert_int_equal(lt_pantilt_servo_pulse(&s, 0.25, 1), 1499);
    assert_int_equal(lt_pantilt_servo_pulse(&s, -0.25, 1), 1501);
    assert_int_equal(lt_pantilt_servo_pulse(&s, 0.0625, 4), 5999);

    /* A narrow custom range. */
    s.direction = 1;
    s.us_per_degree = 11.5;
    s.neutral_us = 1520;
    s.min_us = 1100;
    s.max_us = 1900;
    assert_int_equal(lt_pantilt_servo_pulse(&s, 10.0, 1), 1635);
    assert_int_equal(lt_pantilt_servo_pulse(&s, 1.0, 1), 1532); /* 11.5 -> 12 */
    assert_int_equal(lt_pantilt_servo_pulse(&s, -1.0, 1), 1508); /* -11.5 -> -12 */
    assert_int_equal(lt_pantilt_servo_pulse(&s, 40.0, 1), 1900);
    assert_int_equal(lt_pantilt_servo_pulse(&s, -40.0, 4), 4400);
    s.min_us = s.max_us = s.neutral_us;
    assert_int_equal(lt_pantilt_servo_pulse(&s, 30.0, 1), 1520);
}

/* A servo configuration with every field random but valid. */
static void
random_servo(lt_rng *r, lt_pantilt_servo *s)
{
    s->min_us = lt_rng_range(r, 1, LT_PANTILT_SERVO_MAX_PULSE_US);
    s->max_us = lt_rng_range(r, s->min_us, LT_PANTILT_SERVO_MAX_PULSE_US);
    s->neutral_us = lt_rng_range(r, s->min_us, s->max_us);
    /* 1e-3 .. 1e3 us per degree, log-uniform. */
    s->us_per_degree = pow(10.0, lt_rng_range(r, -3000, 3000) / 1000.0);
    s->direction = lt_rng_range(r, 0, 1) ? 1 : -1;
}

/* An angle: ordinary, huge or infinite. */
static double
random_angle(lt_rng *r)
{
    switch (lt_rng_range(r, 0, 9)) {
    case 0: return DINF;
    case 1: return -DINF;
    case 2: return (lt_rng_range(r, 0, 1) ? 1 : -1) * DBL_MAX;
    case 3: return lt_rng_range(r, -1000000, 1000000) * 1e300;
    default: return lt_rng_range(r, -400000, 400000) / 1000.0;
    }
}

static void
check_pulses(const lt_pantilt_config *cfg, const lt_pantilt_command *cmd)
{
    const lt_pantilt_servo *ps = &cfg->pan_servo, *ts = &cfg->tilt_servo;

    assert_in_range(cmd->pan_us, ps->min_us, ps->max_us);
    assert_in_range(cmd->tilt_us, ts->min_us, ts->max_us);
    assert_in_range(cmd->pan_qus, 4 * ps->min_us, 4 * ps->max_us);
    assert_in_range(cmd->tilt_qus, 4 * ts->min_us, 4 * ts->max_us);
    assert_true(cmd->pan >= cfg->pan_min && cmd->pan <= cfg->pan_max);
    assert_true(cmd->tilt >= cfg->tilt_min && cmd->tilt <= cfg->tilt_max);
    assert_int_equal(cmd->pan_us, lt_pantilt_servo_pulse(ps, cmd->pan, 1));
    assert_int_equal(cmd->tilt_qus, lt_pantilt_servo_pulse(ts, cmd->tilt, 4));
    /* The angle reported is the one the servo is sent: its exact pulse is
     * within rounding of the pulse sent (relative slack for the
     * floating-point product). */
    {
        double exact = ps->neutral_us +
                       ps->direction * cmd->pan * ps->us_per_degree;

        assert_true(fabs(exact - cmd->pan_us) <= 0.5 + 1e-9 * ps->max_us);
        exact = ts->neutral_us + ts->direction * cmd->tilt * ts->us_per_degree;
        assert_true(fabs(exact - cmd->tilt_us) <= 0.5 + 1e-9 * ts->max_us);
    }
}

static void
test_pulse_always_in_range(void **state)
{
    lt_rng r;

    (void)state;
    lt_rng_seed(&r, 0x5e7f0a11u);
    for (int c = 0; c < 400; c++) {
        lt_pantilt_config cfg;
        lt_pantilt_command cmd;
        lt_pantilt *pt;
        int w = lt_rng_range(&r, 1, 4000), h = lt_rng_range(&r, 1, 4000);

        lt_pantilt_config_init(&cfg, w, h);
        cfg.deadband = lt_rng_range(&r, 0, 200000) / 1000.0;
        cfg.step = lt_rng_range(&r, 1, 180000) / 1000.0;
        cfg.pan_min = -lt_rng_range(&r, 0, 180000) / 1000.0;
        cfg.pan_max = lt_rng_range(&r, 0, 180000) / 1000.0;
        cfg.tilt_min = -lt_rng_range(&r, 0, 180000) / 1000.0;
        cfg.tilt_max = lt_rng_range(&r, 0, 180000) / 1000.0;
        random_servo(&r, &cfg.pan_servo);
        random_servo(&r, &cfg.tilt_servo);
        pt = new_head(&cfg);
        assert_int_equal(lt_pantilt_get_command(pt, &cmd), LT_OK);
        check_pulses(&cfg, &cmd);
        assert_int_equal(cmd.pan_us, cfg.pan_servo.neutral_us);
        assert_int_equal(cmd.tilt_qus, 4 * cfg.tilt_servo.neutral_us);

        for (int k = 0; k < 200; k++) {
            int ret;

            if (k % 10 == 9) {
                ret = lt_pantilt_set_angles(pt, random_angle(&r),
                                            random_angle(&r), &cmd);
            } else {
                double x = lt_rng_range(&r, 0, (w - 1) * 4) / 4.0;
                double y = lt_rng_range(&r, 0, (h - 1) * 4) / 4.0;

                ret = lt_pantilt_update(pt, w, h, x, y, &cmd);
                assert_int_equal(cmd.pan_step, cmd.err_x < -cfg.deadband ? -1
                                 : cmd.err_x > cfg.deadband ? 1 : 0);
                assert_int_equal(cmd.tilt_step, cmd.err_y < -cfg.deadband ? -1
                                 : cmd.err_y > cfg.deadband ? 1 : 0);
            }
            assert_int_equal(ret, (cmd.flags & (LT_PANTILT_PAN_MOVED |
                                                LT_PANTILT_TILT_MOVED)) ? 1
                                                                        : 0);
            check_pulses(&cfg, &cmd);
        }
        for (int k = 0; k < 50; k++) {
            lt_pantilt_servo s;
            double a = random_angle(&r);
            int units = lt_rng_range(&r, 1, 1000);
            int p;

            random_servo(&r, &s);
            p = lt_pantilt_servo_pulse(&s, a, units);
            assert_in_range(p, s.min_us * units, s.max_us * units);
        }
        lt_pantilt_free(pt);
    }
}

static void
expect_new_fails(const lt_pantilt_config *cfg, int code, const char *names)
{
    static char sentinel;
    lt_pantilt *pt = (lt_pantilt *)(void *)&sentinel;

    assert_int_equal(lt_pantilt_new(cfg, &pt), code);
    assert_null(pt);
    assert_error_names(names);
}

static void
test_config_checks(void **state)
{
    static const double bad[] = { DNAN, DINF, -DINF };
    lt_pantilt_config cfg, good;
    lt_pantilt *pt;

    (void)state;
    lt_pantilt_config_init(&good, 640, 480);
    assert_int_equal(lt_pantilt_new(&good, NULL), LT_ERROR_NULL);
    assert_error_names("lt_pantilt_new: out is NULL");
    expect_new_fails(NULL, LT_ERROR_NULL, "lt_pantilt_new: cfg is NULL");

#define EXPECT_BAD(field, value, names) \
    do { \
        cfg = good; \
        cfg.field = (value); \
        expect_new_fails(&cfg, LT_ERROR_RANGE, (names)); \
    } while (0)

    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        EXPECT_BAD(deadband, bad[i], "deadband");
        EXPECT_BAD(step, bad[i], "step");
        EXPECT_BAD(pan_min, bad[i], "pan_min");
        EXPECT_BAD(pan_max, bad[i], "pan_max");
        EXPECT_BAD(tilt_min, bad[i], "tilt_min");
        EXPECT_BAD(tilt_max, bad[i], "tilt_max");
        EXPECT_BAD(pan_servo.us_per_degree, bad[i], "pan_servo.us_per_degree");
        EXPECT_BAD(tilt_servo.us_per_degree, bad[i],
                   "tilt_servo.us_per_degree");
    }
    EXPECT_BAD(deadband, -0.5, "lt_pantilt_new: deadband -0.5 is outside "
               "0..65536");
    EXPECT_BAD(deadband, 65536.5, "deadband");
    EXPECT_BAD(step, 0.0, "lt_pantilt_new: step 0 is outside (0, 180]");
    EXPECT_BAD(step, -5.0, "step");
    EXPECT_BAD(step, 180.5, "step");
    EXPECT_BAD(pan_min, 0.5, "lt_pantilt_new: pan_min 0.5 is outside -180..0");
    EXPECT_BAD(pan_min, -180.5, "pan_min");
    EXPECT_BAD(pan_max, -0.5, "pan_max");
    EXPECT_BAD(pan_max, 181.0, "lt_pantilt_new: pan_max 181 is outside 0..180");
    EXPECT_BAD(tilt_min, 1.0, "tilt_min");
    EXPECT_BAD(tilt_max, -1.0, "tilt_max");
    EXPECT_BAD(pan_servo.min_us, 0, "lt_pantilt_new: pan_servo.min_us 0 is "
               "outside 1..20000");
    EXPECT_BAD(pan_servo.min_us, 1600, "pan_servo.neutral_us");
    EXPECT_BAD(pan_servo.max_us, 999, "pan_servo.max_us");
    EXPECT_BAD(pan_servo.max_us, 20001, "pan_servo.max_us");
    EXPECT_BAD(pan_servo.max_us, 1400, "pan_servo.neutral_us");
    EXPECT_BAD(tilt_servo.neutral_us, 999, "lt_pantilt_new: "
               "tilt_servo.neutral_us 999 is outside min_us..max_us "
               "(1000..2000)");
    EXPECT_BAD(tilt_servo.neutral_us, 2001, "tilt_servo.neutral_us");
    EXPECT_BAD(pan_servo.us_per_degree, 0.0, "lt_pantilt_new: "
               "pan_servo.us_per_degree 0 must be positive and finite");
    EXPECT_BAD(pan_servo.us_per_degree, -10.0, "pan_servo.us_per_degree");
    EXPECT_BAD(pan_servo.direction, 0, "lt_pantilt_new: pan_servo.direction "
               "0 must be +1 or -1");
    EXPECT_BAD(tilt_servo.direction, 2, "tilt_servo.direction");
    EXPECT_BAD(tilt_servo.direction, -2, "tilt_servo.direction");
#undef EXPECT_BAD

    /* The extremes of every range are accepted. */
    cfg = good;
    cfg.deadband = 65536.0;
    cfg.step = 180.0;
    cfg.pan_min = -180.0;
    cfg.pan_max = 180.0;
    cfg.tilt_min = 0.0;
    cfg.tilt_max = 0.0;
    cfg.pan_servo.min_us = 1;
    cfg.pan_servo.neutral_us = 1;
    cfg.pan_servo.max_us = LT_PANTILT_SERVO_MAX_PULSE_US;
    cfg.tilt_servo.min_us = cfg.tilt_servo.max_us =
        cfg.tilt_servo.neutral_us = LT_PANTILT_SERVO_MAX_PULSE_US;
    cfg.tilt_servo.direction = -1;
    assert_int_equal(lt_pantilt_new(&cfg, &pt), LT_OK);
    lt_pantilt_free(pt);

    /* lt_pantilt_servo_pulse checks its servo the same way. */
    {
        lt_pantilt_servo s;

        lt_pantilt_servo_init(&s);
        assert_int_equal(lt_pantilt_servo_pulse(NULL, 0.0, 1), LT_ERROR_NULL);
        assert_string_equal(lt_last_error(),
                            "lt_pantilt_servo_pulse: servo is NULL");
        assert_int_equal(lt_pantilt_servo_pulse(&s, DNAN, 1), LT_ERROR_RANGE);
        assert_string_equal(lt_last_error(),
                            "lt_pantilt_servo_pulse: angle is NaN");
        assert_int_equal(lt_pantilt_servo_pulse(&s, 0.0, 0), LT_ERROR_RANGE);
        assert_string_equal(lt_last_error(), "lt_pantilt_servo_pulse: units 0 "
                            "is outside 1..1000");
        assert_int_equal(lt_pantilt_servo_pulse(&s, 0.0, 1001),
                         LT_ERROR_RANGE);
        assert_int_equal(lt_pantilt_servo_pulse(&s, 0.0, 1000), 1500000);
        s.us_per_degree = DNAN;
        assert_int_equal(lt_pantilt_servo_pulse(&s, 0.0, 1), LT_ERROR_RANGE);
        assert_error_names("lt_pantilt_servo_pulse: servo.us_per_degree");
        lt_pantilt_servo_init(&s);
        s.max_us = 0;
        assert_int_equal(lt_pantilt_servo_pulse(&s, 0.0, 1), LT_ERROR_RANGE);
        assert_error_names("servo.max_us");
        lt_pantilt_servo_init(&s);
        s.direction = 0;
        assert_int_equal(lt_pantilt_servo_pulse(&s, 0.0, 1), LT_ERROR_RANGE);
        assert_error_names("servo.direction");
    }
}

static void
test_argument_checks(void **state)
{
    lt_pantilt_config cfg, got;
    lt_pantilt_command cmd, before, after;
    lt_pantilt *pt;

    (void)state;
    lt_pantilt_config_init(&cfg, 640, 480);
    pt = new_head(&cfg);
    assert_int_equal(lt_pantilt_set_angles(pt, 10.0, -10.0, &before), 1);

    assert_int_equal(lt_pantilt_update(NULL, 640, 480, 0, 0, &cmd),
                     LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_pantilt_update: pt is NULL");
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 0, 0, NULL),
                     LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_pantilt_update: out is NULL");
    assert_int_equal(lt_pantilt_update(pt, 0, 480, 0, 0, &cmd), LT_ERROR_SIZE);
    assert_string_equal(lt_last_error(), "lt_pantilt_update: frame 0x480 is "
                        "outside 1x1..65536x65536");
    assert_int_equal(lt_pantilt_update(pt, 640, -1, 0, 0, &cmd),
                     LT_ERROR_SIZE);
    assert_int_equal(lt_pantilt_update(pt, 65537, 480, 0, 0, &cmd),
                     LT_ERROR_SIZE);
    assert_int_equal(lt_pantilt_update(pt, 640, 65537, 0, 0, &cmd),
                     LT_ERROR_SIZE);
    assert_int_equal(lt_pantilt_update(pt, 640, 480, -0.5, 0, &cmd),
                     LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_pantilt_update: target_x -0.5 "
                        "is outside 0..639");
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 639.25, 0, &cmd),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 0, 479.5, &cmd),
                     LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_pantilt_update: target_y 479.5 "
                        "is outside 0..479");
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 0, -1, &cmd),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_pantilt_update(pt, 640, 480, DNAN, 0, &cmd),
                     LT_ERROR_RANGE);
    assert_error_names("target_x");
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 0, DNAN, &cmd),
                     LT_ERROR_RANGE);
    assert_error_names("target_y");
    assert_int_equal(lt_pantilt_update(pt, 640, 480, DINF, 0, &cmd),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 0, -DINF, &cmd),
                     LT_ERROR_RANGE);

    assert_int_equal(lt_pantilt_set_angles(NULL, 0, 0, &cmd), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_pantilt_set_angles: pt is NULL");
    assert_int_equal(lt_pantilt_set_angles(pt, DNAN, 0, &cmd), LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_pantilt_set_angles: pan is NaN");
    assert_int_equal(lt_pantilt_set_angles(pt, 0, DNAN, &cmd), LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_pantilt_set_angles: tilt is NaN");
    assert_int_equal(lt_pantilt_home(NULL, &cmd), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_pantilt_home: pt is NULL");
    assert_int_equal(lt_pantilt_get_command(NULL, &cmd), LT_ERROR_NULL);
    assert_int_equal(lt_pantilt_get_command(pt, NULL), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_pantilt_get_command: out is NULL");
    assert_int_equal(lt_pantilt_get_config(NULL, &got), LT_ERROR_NULL);
    assert_int_equal(lt_pantilt_get_config(pt, NULL), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_pantilt_get_config: cfg is NULL");

    assert_int_equal(lt_pantilt_set_deadband(NULL, 1.0), LT_ERROR_NULL);
    assert_int_equal(lt_pantilt_set_deadband(pt, DNAN), LT_ERROR_RANGE);
    assert_error_names("lt_pantilt_set_deadband: deadband");
    assert_int_equal(lt_pantilt_set_deadband(pt, -1.0), LT_ERROR_RANGE);
    assert_int_equal(lt_pantilt_set_deadband(pt, DINF), LT_ERROR_RANGE);
    assert_int_equal(lt_pantilt_set_step(NULL, 1.0), LT_ERROR_NULL);
    assert_int_equal(lt_pantilt_set_step(pt, DNAN), LT_ERROR_RANGE);
    assert_error_names("lt_pantilt_set_step: step");
    assert_int_equal(lt_pantilt_set_step(pt, 0.0), LT_ERROR_RANGE);
    assert_int_equal(lt_pantilt_set_step(pt, DINF), LT_ERROR_RANGE);

    /* Nothing above changed the head. */
    assert_int_equal(lt_pantilt_get_command(pt, &after), LT_OK);
    assert_true(after.pan == before.pan && after.tilt == before.tilt);
    assert_int_equal(after.pan_us, 1600);
    assert_int_equal(after.tilt_us, 1400);
    assert_int_equal(lt_pantilt_get_config(pt, &got), LT_OK);
    assert_config_equal(&got, &cfg);

    /* The setters take effect. */
    assert_int_equal(lt_pantilt_set_deadband(pt, 100.0), LT_OK);
    assert_int_equal(lt_pantilt_set_step(pt, 2.5), LT_OK);
    assert_int_equal(lt_pantilt_get_config(pt, &got), LT_OK);
    assert_true(got.deadband == 100.0 && got.step == 2.5);
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 419.5, 139.5, &cmd), 0);
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 420, 139, &cmd), 1);
    assert_true(cmd.pan == 12.5 && cmd.tilt == -12.5);
    assert_int_equal(cmd.pan_us, 1625);
    assert_int_equal(cmd.tilt_us, 1375);
    lt_pantilt_free(pt);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_deadband_edges),
        cmocka_unit_test(test_directions),
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_reachable_limits),
        cmocka_unit_test(test_servo_pulse),
        cmocka_unit_test(test_pulse_always_in_range),
        cmocka_unit_test(test_config_checks),
        cmocka_unit_test(test_argument_checks),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* libFuzzer target: the pan-tilt law and the angle-to-pulse mapping, with
 * configurations, frame sizes, targets and angles from the input (NaN,
 * infinities and huge values included).  Whatever the input, no pulse
 * outside the configured [min_us, max_us] may come out, and no angle
 * beyond the limits; that is the servo-safety property. */
#include <libtrack/libtrack.h>
#include <libtrack/lt-servo.h>

#include "fuzz-common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void read_servo(fz_reader *r, lt_pantilt_servo *m)
{
    lt_pantilt_servo_init(m);
    if (fz_u8(r) & 1) {
        m->min_us = fz_int(r, 1, 3000);
        m->max_us = fz_int(r, 1, 3000);
        m->neutral_us = fz_int(r, 1, 3000);
        m->us_per_degree = fz_double(r, 0, 40);
        m->direction = fz_u8(r) & 1 ? -1 : 1;
        if (fz_u8(r) == 0)
            m->direction = fz_int(r, -2, 2);
    }
}

static void check_command(const lt_pantilt_config *c,
                          const lt_pantilt_command *cmd)
{
    FZ_CHECK(cmd->pan_us >= c->pan_servo.min_us &&
                 cmd->pan_us <= c->pan_servo.max_us,
             "pan pulse %d us outside %d..%d", cmd->pan_us,
             c->pan_servo.min_us, c->pan_servo.max_us);
    FZ_CHECK(cmd->tilt_us >= c->tilt_servo.min_us &&
                 cmd->tilt_us <= c->tilt_servo.max_us,
             "tilt pulse %d us outside %d..%d", cmd->tilt_us,
             c->tilt_servo.min_us, c->tilt_servo.max_us);
    FZ_CHECK(cmd->pan_qus >= 4 * c->pan_servo.min_us &&
                 cmd->pan_qus <= 4 * c->pan_servo.max_us,
             "pan pulse %d qus outside %d..%d us", cmd->pan_qus,
             c->pan_servo.min_us, c->pan_servo.max_us);
    FZ_CHECK(cmd->tilt_qus >= 4 * c->tilt_servo.min_us &&
                 cmd->tilt_qus <= 4 * c->tilt_servo.max_us,
             "tilt pulse %d qus outside %d..%d us", cmd->tilt_qus,
             c->tilt_servo.min_us, c->tilt_servo.max_us);
    FZ_CHECK(cmd->pan >= c->pan_min && cmd->pan <= c->pan_max,
             "pan %g outside %g..%g", cmd->pan, c->pan_min, c->pan_max);
    FZ_CHECK(cmd->tilt >= c->tilt_min && cmd->tilt <= c->tilt_max,
             "tilt %g outside %g..%g", cmd->tilt, c->tilt_min, c->tilt_max);
    /* The Maestro target sent from it is always encodable. */
    FZ_CHECK(cmd->pan_qus <= LT_SERVO_TARGET_MAX * 5 &&
                 cmd->tilt_qus <= LT_SERVO_TARGET_MAX * 5, "huge qus");
}

static void check_map_pulse(fz_reader *r)
{
    lt_pantilt_servo m;
    double angle;
    int units, rc;

    read_servo(r, &m);
    angle = fz_double(r, -400, 400);
    units = fz_int(r, 1, 8);
    rc = lt_pantilt_servo_pulse(&m, angle, units);
    if (rc < 0) {
        FZ_CHECK(*lt_last_error() != '\0', "map_pulse: rc %d, no message", rc);
        return;
    }
    FZ_CHECK(units >= 1 && units <= 1000 && angle == angle,
             "accepted units %d, angle %g", units, angle);
    FZ_CHECK(m.min_us >= 1 && m.min_us <= m.max_us &&
                 m.max_us <= LT_PANTILT_SERVO_MAX_PULSE_US,
             "accepted servo range %d..%d", m.min_us, m.max_us);
    FZ_CHECK((int64_t)rc >= (int64_t)m.min_us * units &&
                 (int64_t)rc <= (int64_t)m.max_us * units,
             "pulse %d outside %d..%d (units %d)", rc, m.min_us, m.max_us,
             units);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_reader r = {data, size};
    lt_pantilt_config cfg, got;
    lt_pantilt_command cmd;
    lt_pantilt *pt = NULL;
    int w = fz_int(&r, 1, 2000), h = fz_int(&r, 1, 2000);
    int i, steps, rc;
    uint8_t k;

    check_map_pulse(&r);

    lt_pantilt_config_init(&cfg, w, h);
    k = fz_u8(&r);
    if (k & 1)
        cfg.deadband = fz_double(&r, 0, 200);
    if (k & 2)
        cfg.step = fz_double(&r, 0, 30);
    if (k & 4) {
        cfg.pan_min = fz_double(&r, -190, 10);
        cfg.pan_max = fz_double(&r, -10, 190);
        cfg.tilt_min = fz_double(&r, -190, 10);
        cfg.tilt_max = fz_double(&r, -10, 190);
    }
    if (k & 8)
        read_servo(&r, &cfg.pan_servo);
    if (k & 16)
        read_servo(&r, &cfg.tilt_servo);
    rc = lt_pantilt_new(&cfg, &pt);
    if (rc < 0) {
        FZ_CHECK(*lt_last_error() != '\0', "new: rc %d, no message", rc);
        return 0;
    }
    FZ_CHECK(lt_pantilt_get_config(pt, &got) == 0, "get_config");
    FZ_CHECK(lt_pantilt_get_command(pt, &cmd) == 0, "get_command");
    check_command(&got, &cmd);

    steps = fz_range(&r, 1, 40);
    for (i = 0; i < steps; i++) {
        int op = fz_u8(&r) % 8;

        memset(&cmd, 0, sizeof cmd);
        switch (op) {
        case 0:
        case 1:
        case 2:
        case 3: {
            int fw = fz_int(&r, 1, 2000), fh = fz_int(&r, 1, 2000);
            double tx = fz_double(&r, -10, (double)fw + 10);
            double ty = fz_double(&r, -10, (double)fh + 10);

            rc = lt_pantilt_update(pt, fw, fh, tx, ty, &cmd);
            break;
        }
        case 4:
            rc = lt_pantilt_set_angles(pt, fz_double(&r, -400, 400),
                                       fz_double(&r, -400, 400), &cmd);
            break;
        case 5:
            rc = lt_pantilt_home(pt, &cmd);
            break;
        case 6:
            lt_pantilt_set_deadband(pt, fz_double(&r, 0, 200));
            rc = -1;
            break;
        default:
            lt_pantilt_set_step(pt, fz_double(&r, 0, 60));
            rc = -1;
            break;
        }
        if (rc >= 0)
            check_command(&got, &cmd);
        FZ_CHECK(lt_pantilt_get_command(pt, &cmd) == 0, "get_command");
        check_command(&got, &cmd);
    }
    lt_pantilt_free(pt);
    return 0;
}

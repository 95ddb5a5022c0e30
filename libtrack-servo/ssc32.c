/* libtrack-servo: the Lynxmotion SSC-32 / SSC-32U, its text protocol on a
 * serial port: the line encoder (pure) and the backend. */
#include <stdio.h>
#include <string.h>

#include "servo-private.h"

/* One Maestro speed unit, 0.25 us per 10 ms, in the SSC-32's us per
 * second. */
#define SSC32_US_PER_S_PER_UNIT 25

int
lt_ssc32_encode_move(char *buf, size_t size, int n, const int *channels,
                     const int *pulse_us, const int *speeds)
{
    size_t len = 0;

    if (!buf)
        return lt_fail(LT_ERROR_NULL, "%s: buf is NULL", __func__);
    if (size > 0)
        buf[0] = '\0';
    if (!channels || !pulse_us)
        return lt_fail(LT_ERROR_NULL, "%s: %s is NULL", __func__,
                       !channels ? "channels" : "pulse_us");
    if (n < 1 || n > LT_SSC32_CHANNELS)
        return lt_fail(LT_ERROR_RANGE, "%s: n %d is outside 1..%d", __func__,
                       n, LT_SSC32_CHANNELS);
    /* Everything is checked before anything is written, so that a bad
     * servo never leaves a partial line that would move the others. */
    for (int i = 0; i < n; i++) {
        if (channels[i] < 0 || channels[i] >= LT_SSC32_CHANNELS)
            return lt_fail(LT_ERROR_RANGE, "%s: channels[%d] %d is outside "
                           "0..%d", __func__, i, channels[i],
                           LT_SSC32_CHANNELS - 1);
        if (pulse_us[i] < LT_SSC32_PULSE_MIN_US ||
            pulse_us[i] > LT_SSC32_PULSE_MAX_US)
            return lt_fail(LT_ERROR_RANGE, "%s: pulse_us[%d] %d is outside "
                           "%d..%d us", __func__, i, pulse_us[i],
                           LT_SSC32_PULSE_MIN_US, LT_SSC32_PULSE_MAX_US);
        if (speeds && (speeds[i] < 0 || speeds[i] > LT_SSC32_SPEED_MAX))
            return lt_fail(LT_ERROR_RANGE, "%s: speeds[%d] %d is outside "
                           "0..%d us/s", __func__, i, speeds[i],
                           LT_SSC32_SPEED_MAX);
    }
    for (int i = 0; i < n; i++) {
        int w;

        if (speeds && speeds[i] > 0)
            w = snprintf(buf + len, size - len, "#%dP%dS%d", channels[i],
                         pulse_us[i], speeds[i]);
        else
            w = snprintf(buf + len, size - len, "#%dP%d", channels[i],
                         pulse_us[i]);
        if (w < 0 || (size_t)w >= size - len)
            goto too_small;
        len += (size_t)w;
    }
    /* The carriage return ends the group: every servo in it starts then. */
    if (size - len < 2)
        goto too_small;
    buf[len++] = '\r';
    buf[len] = '\0';
    return (int)len;

too_small:
    if (size > 0)
        buf[0] = '\0';
    return lt_fail(LT_ERROR_SIZE, "%s: size %zu is too small for the line",
                   __func__, size);
}

static int
ssc32_open(lt_servo *servo)
{
    return lt_servo_serial_open(servo, "SSC-32", "Lynxmotion SSC-32",
                                LT_SSC32_CHANNELS);
}

static int
ssc32_set_targets(lt_servo *servo, int n, const int *channels,
                  const int *targets)
{
    char line[LT_SERVO_CHANNELS_MAX * LT_SSC32_MOVE_SIZE];
    int pulse[LT_SERVO_CHANNELS_MAX], speed[LT_SERVO_CHANNELS_MAX];
    int len;

    for (int i = 0; i < n; i++) {
        /* Quarter-microseconds to the nearest microsecond, halves up. */
        pulse[i] = (targets[i] + 2) / 4;
        speed[i] = servo->speed[channels[i]] * SSC32_US_PER_S_PER_UNIT;
    }
    len = lt_ssc32_encode_move(line, sizeof line, n, channels, pulse, speed);
    if (len < 0)
        return len;
    return lt_servo_serial_write(servo, line, (size_t)len);
}

const lt_servo_backend lt_servo_ssc32_backend = {
    .name = "ssc32",
    .max_channels = LT_SSC32_CHANNELS,
    .min_target = LT_SSC32_PULSE_MIN_US * 4,
    .max_target = LT_SSC32_PULSE_MAX_US * 4,
    .max_speed = LT_SSC32_SPEED_MAX / SSC32_US_PER_S_PER_UNIT,
    .has_accel = false,
    .open = ssc32_open,
    .close = lt_servo_serial_close,
    .set_targets = ssc32_set_targets,
    .set_speed = NULL,
    .set_accel = NULL,
};

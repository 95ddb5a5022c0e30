/* libtrack-servo: the Pololu Maestro on a serial port (its USB Command Port,
 * /dev/ttyACM0, or its TTL UART), compact protocol.  Write-only: the
 * commands used have no reply. */
#include "servo-private.h"

/* The port does not say which model is behind it; the protocol takes
 * channels up to the largest model's. */
static int
maestro_serial_open(lt_servo *servo)
{
    return lt_servo_serial_open(servo, "Maestro",
                                "Pololu Maestro, compact protocol",
                                LT_MAESTRO_CHANNELS);
}

static int
maestro_serial_set_targets(lt_servo *servo, int n, const int *channels,
                           const int *targets)
{
    uint8_t buf[LT_SERVO_CHANNELS_MAX * LT_MAESTRO_COMMAND_SIZE];
    size_t len = 0;

    /* One write for all of them, so that pan and tilt leave together. */
    for (int i = 0; i < n; i++) {
        int ret = lt_maestro_encode_target(buf + len, sizeof buf - len,
                                           channels[i], targets[i]);

        if (ret < 0)
            return ret;
        len += (size_t)ret;
    }
    return lt_servo_serial_write(servo, buf, len);
}

static int
maestro_serial_set_speed(lt_servo *servo, int channel, int speed)
{
    uint8_t buf[LT_MAESTRO_COMMAND_SIZE];
    int ret = lt_maestro_encode_speed(buf, sizeof buf, channel, speed);

    return ret < 0 ? ret : lt_servo_serial_write(servo, buf, (size_t)ret);
}

static int
maestro_serial_set_accel(lt_servo *servo, int channel, int accel)
{
    uint8_t buf[LT_MAESTRO_COMMAND_SIZE];
    int ret = lt_maestro_encode_accel(buf, sizeof buf, channel, accel);

    return ret < 0 ? ret : lt_servo_serial_write(servo, buf, (size_t)ret);
}

const lt_servo_backend lt_servo_maestro_serial_backend = {
    .name = "maestro-serial",
    .max_channels = LT_MAESTRO_CHANNELS,
    .min_target = 0,
    .max_target = LT_SERVO_TARGET_MAX,
    .max_speed = LT_SERVO_SPEED_MAX,
    .has_accel = true,
    .open = maestro_serial_open,
    .close = lt_servo_serial_close,
    .set_targets = maestro_serial_set_targets,
    .set_speed = maestro_serial_set_speed,
    .set_accel = maestro_serial_set_accel,
};

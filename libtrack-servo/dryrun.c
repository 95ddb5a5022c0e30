/* libtrack-servo: the dry run, a backend that sends nothing.  It accepts what
 * any controller accepts (32 channels, every encodable target), so that a
 * pipeline set up for either controller can rehearse with it; the
 * servo's log holds what would have been sent. */
#include <stdio.h>

#include "servo-private.h"

static int
dry_run_open(lt_servo *servo)
{
    servo->channels = LT_SERVO_CHANNELS_MAX;
    snprintf(servo->label, sizeof servo->label, "dry run (sends nothing)");
    return LT_OK;
}

static void
dry_run_close(lt_servo *servo)
{
    (void)servo;
}

static int
dry_run_set_targets(lt_servo *servo, int n, const int *channels,
                    const int *targets)
{
    (void)servo;
    (void)n;
    (void)channels;
    (void)targets;
    return LT_OK;
}

static int
dry_run_set_value(lt_servo *servo, int channel, int value)
{
    (void)servo;
    (void)channel;
    (void)value;
    return LT_OK;
}

const lt_servo_backend lt_servo_dry_run_backend = {
    .name = "dry-run",
    .max_channels = LT_SERVO_CHANNELS_MAX,
    .min_target = 0,
    .max_target = LT_SERVO_TARGET_MAX,
    .max_speed = LT_SERVO_SPEED_MAX,
    .has_accel = true,
    .open = dry_run_open,
    .close = dry_run_close,
    .set_targets = dry_run_set_targets,
    .set_speed = dry_run_set_value,
    .set_accel = dry_run_set_value,
};

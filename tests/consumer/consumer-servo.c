/* A user of libtrack-servo outside its tree: the pan-tilt law's first step
 * towards a target right of centre, sent to the dry run and read back from
 * its log. */
#include <stdio.h>

#include <libtrack/libtrack.h>
#include <libtrack/lt-servo.h>

int
main(void)
{
    lt_pantilt_config cfg;
    lt_pantilt_command cmd;
    lt_pantilt *pt;
    lt_servo *servo;
    lt_servo_record rec[2];
    int channels[2] = { 0, 1 };
    int targets[2];
    int n;

    lt_pantilt_config_init(&cfg, 640, 480);
    if (lt_pantilt_new(&cfg, &pt) < 0)
        return 1;
    if (lt_pantilt_update(pt, 640, 480, 600.0, 240.0, &cmd) < 0)
        return 1;
    lt_pantilt_free(pt);
    if (lt_servo_open("dry-run", NULL, &servo) < 0)
        return 1;
    targets[0] = cmd.pan_qus;
    targets[1] = cmd.tilt_qus;
    if (lt_servo_set_targets(servo, 2, channels, targets) < 0)
        return 1;
    n = lt_servo_log_read(servo, rec, 2);
    printf("libtrack-servo %s: %s sent pan %d, tilt %d (1/4 us)\n",
           lt_version(), lt_servo_name(servo), rec[0].value, rec[1].value);
    lt_servo_close(servo);
    /* Its errors reach libtrack's lt_last_error(). */
    if (lt_servo_open("usb:", NULL, &servo) != LT_ERROR_PARSE ||
        lt_last_error()[0] == '\0')
        return 1;
    /* A 5 degree pan step at 10 us a degree: 1550 us, 6200 quarters. */
    return n == 2 && rec[0].value == 6200 && rec[1].value == 6000 ? 0 : 1;
}

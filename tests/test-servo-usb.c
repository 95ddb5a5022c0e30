/* The Maestro's native-USB backend through the real libusb, against Pololu
 * Maestros that umockdev emulates in this process (maestro-emu.h): each
 * device answers control transfers as the firmware would and records
 * them, so that each test checks every request, value and index the servo
 * layer sent.  Must run under umockdev-wrapper (LD_PRELOAD of
 * libumockdev-preload), which tests/meson.build arranges. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <libusb.h>
#include <umockdev.h>

#include <libtrack/libtrack.h>
#include <libtrack/lt-servo.h>
#include "maestro-emu.h"

typedef struct {
    UMockdevTestbed *testbed;
    maestro_emu a, b, boot;
} fixture;

static int
setup(void **state)
{
    fixture *f = g_new0(fixture, 1);

    f->testbed = umockdev_testbed_new();
    emu_init(&f->a, "/devices/pci0000:00/0000:00:14.0/usb1/1-2", 1, 5,
             0x008a, 12, "00012345",
             "Pololu Mini Maestro 12-Channel USB Servo Controller");
    emu_init(&f->b, "/devices/pci0000:00/0000:00:14.0/usb1/1-3", 1, 6,
             0x0089, 6, "00099999",
             "Pololu Micro Maestro 6-Servo Controller");
    emu_init(&f->boot, "/devices/pci0000:00/0000:00:14.0/usb1/1-4", 1, 7,
             0x0088, 0, "00055555", "Pololu Maestro bootloader");
    emu_add(f->testbed, &f->a);
    *state = f;
    return 0;
}

static int
teardown(void **state)
{
    fixture *f = *state;

    g_clear_object(&f->testbed);
    emu_clear(&f->a);
    emu_clear(&f->b);
    emu_clear(&f->boot);
    g_free(f);
    return 0;
}

/* ---- Tests ------------------------------------------------------------ */

static void
test_environment(void **state)
{
    libusb_context *ctx;
    libusb_device **list;
    ssize_t n;

    (void)state;
    /* Without the preload library the tests would reach the real bus. */
    assert_true(umockdev_in_mock_environment());
    assert_int_equal(libusb_init(&ctx), 0);
    n = libusb_get_device_list(ctx, &list);
    assert_int_equal(n, 1);
    libusb_free_device_list(list, 1);
    libusb_exit(ctx);
}

static void
test_open_and_commands(void **state)
{
    fixture *f = *state;
    lt_servo *servo;
    int from, before, ch[2] = { 0, 1 }, tgt[2] = { 4000, 8000 };
    lt_servo_record rec[16];

    assert_int_equal(lt_servo_open("usb", NULL, &servo), 0);
    assert_string_equal(lt_servo_name(servo), "Pololu Mini Maestro 12 "
                        "(USB 1ffb:008a, serial 00012345)");
    assert_int_equal(lt_servo_channels(servo), 12);
    assert_int_equal(lt_servo_kind_of(servo), LT_SERVO_MAESTRO_USB);
    assert_int_equal(lt_servo_connected(servo), 1);

    /* Opening read the serial number: the language list, then string 3
     * in US English; and sent nothing else. */
    g_mutex_lock(&f->a.lock);
    assert_int_equal(f->a.log_len, 2);
    assert_int_equal(f->a.log[0].request_type, 0x80);
    assert_int_equal(f->a.log[0].request, 6);
    assert_int_equal(f->a.log[0].value, 0x0300);
    assert_int_equal(f->a.log[1].value, 0x0303);
    assert_int_equal(f->a.log[1].index, 0x0409);
    g_mutex_unlock(&f->a.lock);
    from = emu_log_len(&f->a);

    assert_int_equal(lt_servo_set_target(servo, 0, 6000), 0);
    emu_expect_vendor(&f->a, &from, 0x85, 6000, 0);
    assert_int_equal(lt_servo_set_speed(servo, 1, 140), 0);
    emu_expect_vendor(&f->a, &from, 0x84, 140, 1);
    assert_int_equal(lt_servo_set_accel(servo, 1, 4), 0);
    emu_expect_vendor(&f->a, &from, 0x84, 4, 0x81);
    assert_int_equal(lt_servo_set_targets(servo, 2, ch, tgt), 0);
    emu_expect_vendor(&f->a, &from, 0x85, 4000, 0);
    emu_expect_vendor(&f->a, &from, 0x85, 8000, 1);
    assert_int_equal(lt_servo_set_target(servo, 11, 16383), 0);
    emu_expect_vendor(&f->a, &from, 0x85, 16383, 11);
    assert_int_equal(lt_servo_set_target(servo, 2, 0), 0);
    emu_expect_vendor(&f->a, &from, 0x85, 0, 2);

    /* The emulated firmware took them. */
    assert_int_equal(f->a.target[0], 4000);
    assert_int_equal(f->a.target[1], 8000);
    assert_int_equal(f->a.speed[1], 140);
    assert_int_equal(f->a.accel[1], 4);

    /* Refused values never reach the bus. */
    before = emu_submits(&f->a);
    assert_int_equal(lt_servo_set_target(servo, 0, 16384), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_target(servo, 0, -1), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_target(servo, 12, 6000), LT_ERROR_RANGE);
    assert_non_null(strstr(lt_last_error(), "channel 12 is outside 0..11"));
    assert_int_equal(lt_servo_set_speed(servo, 0, 16384), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_accel(servo, 0, 256), LT_ERROR_RANGE);
    tgt[1] = 20000;
    assert_int_equal(lt_servo_set_targets(servo, 2, ch, tgt),
                     LT_ERROR_RANGE);
    assert_int_equal(emu_submits(&f->a), before);
    emu_expect_no_more(&f->a, from);

    /* No interface was claimed and no driver detached. */
    assert_int_equal(f->a.claims, 0);

    assert_int_equal(lt_servo_log_read(servo, rec, 16), 7);
    assert_int_equal(rec[0].op, LT_SERVO_OP_TARGET);
    assert_int_equal(rec[0].value, 6000);
    assert_int_equal(rec[2].op, LT_SERVO_OP_ACCEL);
    assert_int_equal(rec[6].channel, 2);
    for (int i = 0; i < 7; i++) {
        assert_int_equal(rec[i].seq, (uint64_t)i);
        assert_int_equal(rec[i].result, 0);
    }
    lt_servo_close(servo);
}

/* The pan-tilt law drives the servos: a target off to the right of a
 * 640 x 480 frame steps pan by 5 degrees (+50 us, 200 quarter-us) each
 * frame, tilt stays at neutral; the device sees exactly those. */
static void
test_pantilt_moves(void **state)
{
    fixture *f = *state;
    lt_pantilt_config cfg;
    lt_pantilt *pt;
    lt_pantilt_command cmd;
    lt_servo *servo;
    int from, ch[2] = { 0, 1 }, tgt[2];

    assert_int_equal(lt_servo_open("usb", NULL, &servo), 0);
    from = emu_log_len(&f->a);
    lt_pantilt_config_init(&cfg, 640, 480);
    assert_int_equal(lt_pantilt_new(&cfg, &pt), 0);
    for (int frame = 1; frame <= 3; frame++) {
        assert_int_equal(lt_pantilt_update(pt, 640, 480, 600.0, 240.0, &cmd),
                         1);
        tgt[0] = cmd.pan_qus;
        tgt[1] = cmd.tilt_qus;
        assert_int_equal(lt_servo_set_targets(servo, 2, ch, tgt), 0);
        emu_expect_vendor(&f->a, &from, 0x85, 6000 + 200 * frame, 0);
        emu_expect_vendor(&f->a, &from, 0x85, 6000, 1);
    }
    /* In the dead band: no move, so nothing to send. */
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 320.0, 240.0, &cmd), 0);
    emu_expect_no_more(&f->a, from);
    lt_pantilt_free(pt);
    lt_servo_close(servo);
}

static void
test_select_by_serial(void **state)
{
    fixture *f = *state;
    lt_servo *servo;
    int from_a, from_b;

    emu_add(f->testbed, &f->b);
    /* A Maestro in its bootloader (product 0x0088) is not one to drive,
     * nor even to open. */
    emu_add(f->testbed, &f->boot);
    from_a = emu_log_len(&f->a);
    from_b = emu_log_len(&f->b);
    assert_int_equal(lt_servo_open("usb:00099999", NULL, &servo), 0);
    assert_string_equal(lt_servo_name(servo), "Pololu Micro Maestro 6 "
                        "(USB 1ffb:0089, serial 00099999)");
    assert_int_equal(lt_servo_channels(servo), 6);
    from_b = emu_log_len(&f->b);
    assert_int_equal(lt_servo_set_target(servo, 5, 7000), 0);
    emu_expect_vendor(&f->b, &from_b, 0x85, 7000, 5);
    assert_int_equal(lt_servo_set_target(servo, 6, 7000), LT_ERROR_RANGE);
    emu_expect_no_more(&f->a, from_a);
    lt_servo_close(servo);

    assert_int_equal(lt_servo_open("usb:00012345", NULL, &servo), 0);
    assert_int_equal(lt_servo_channels(servo), 12);
    from_a = emu_log_len(&f->a);
    assert_int_equal(lt_servo_set_target(servo, 11, 5000), 0);
    emu_expect_vendor(&f->a, &from_a, 0x85, 5000, 11);
    lt_servo_close(servo);

    assert_int_equal(lt_servo_open("usb:424242", NULL, &servo),
                     LT_ERROR_NO_DEVICE);
    assert_null(servo);
    assert_non_null(strstr(lt_last_error(), "no Pololu Maestro with serial "
                           "number 424242 found (found: "));
    assert_non_null(strstr(lt_last_error(), "00012345"));
    assert_non_null(strstr(lt_last_error(), "00099999"));
    assert_null(strstr(lt_last_error(), "00055555"));
    assert_int_equal(emu_log_len(&f->boot), 0);
    assert_int_equal(emu_submits(&f->boot), 0);
}

static void
test_no_device(void **state)
{
    fixture *f = *state;
    lt_servo *servo = (lt_servo *)&servo;

    emu_remove(f->testbed, &f->a);
    assert_int_equal(lt_servo_open("usb", NULL, &servo), LT_ERROR_NO_DEVICE);
    assert_null(servo);
    assert_string_equal(lt_last_error(), "lt_servo_open: no Pololu Maestro "
                        "(USB 1ffb:0089/008a/008b/008c) found");
    assert_int_equal(lt_servo_open("usb:00012345", NULL, &servo),
                     LT_ERROR_NO_DEVICE);
    assert_string_equal(lt_last_error(), "lt_servo_open: no Pololu Maestro "
                        "with serial number 00012345 found (found: none)");
}

/* Pulled out while in use, then plugged back in. */
static void
test_unplug_and_reconnect(void **state)
{
    fixture *f = *state;
    lt_servo *servo;
    lt_servo_record rec[32];
    int from, before, n;

    assert_int_equal(lt_servo_open("usb", NULL, &servo), 0);
    assert_int_equal(lt_servo_set_speed(servo, 0, 50), 0);
    assert_int_equal(lt_servo_set_accel(servo, 1, 3), 0);
    assert_int_equal(lt_servo_set_target(servo, 0, 6000), 0);

    /* The cable goes: the kernel fails the next transfer with ENODEV. */
    g_mutex_lock(&f->a.lock);
    f->a.unplugged = true;
    g_mutex_unlock(&f->a.lock);
    assert_int_equal(lt_servo_set_target(servo, 0, 6400), LT_ERROR_NO_DEVICE);
    assert_int_equal(lt_servo_connected(servo), 0);
    assert_non_null(strstr(lt_last_error(), "lt_servo_set_target: "));
    assert_non_null(strstr(lt_last_error(), "No such device"));

    /* While lost, commands fail at once without touching the bus; a speed
     * set meanwhile is kept for the reconnection. */
    before = emu_submits(&f->a);
    assert_int_equal(lt_servo_set_target(servo, 0, 6800), LT_ERROR_NO_DEVICE);
    assert_non_null(strstr(lt_last_error(), "was disconnected"));
    assert_int_equal(lt_servo_set_speed(servo, 2, 77), LT_ERROR_NO_DEVICE);
    assert_int_equal(emu_submits(&f->a), before);

    /* The device leaves sysfs: reconnecting finds nothing. */
    emu_remove(f->testbed, &f->a);
    assert_int_equal(lt_servo_reopen(servo), LT_ERROR_NO_DEVICE);
    assert_string_equal(lt_last_error(), "lt_servo_reopen: no Pololu Maestro "
                        "(USB 1ffb:0089/008a/008b/008c) found");
    assert_int_equal(lt_servo_connected(servo), 0);
    assert_int_equal(lt_servo_set_target(servo, 0, 6000), LT_ERROR_NO_DEVICE);

    /* Back again (a power cycle: the firmware forgot its settings). */
    g_mutex_lock(&f->a.lock);
    f->a.unplugged = false;
    f->a.speed[0] = f->a.accel[1] = f->a.speed[2] = 0;
    g_mutex_unlock(&f->a.lock);
    emu_add(f->testbed, &f->a);
    from = emu_log_len(&f->a);
    assert_int_equal(lt_servo_reopen(servo), 0);
    assert_int_equal(lt_servo_connected(servo), 1);
    /* The reconnection re-sent the speeds and the acceleration, in channel
     * order, the one set while lost included. */
    emu_expect_vendor(&f->a, &from, 0x84, 50, 0);
    emu_expect_vendor(&f->a, &from, 0x84, 3, 0x81);
    emu_expect_vendor(&f->a, &from, 0x84, 77, 2);
    emu_expect_no_more(&f->a, from);
    assert_int_equal(f->a.speed[0], 50);
    assert_int_equal(f->a.accel[1], 3);
    assert_int_equal(lt_servo_set_target(servo, 0, 6800), 0);
    emu_expect_vendor(&f->a, &from, 0x85, 6800, 0);

    /* The log tells the story. */
    n = lt_servo_log_read(servo, rec, 32);
    assert_int_equal(n, 11);
    assert_int_equal(rec[3].value, 6400);
    assert_int_equal(rec[3].result, LT_ERROR_NO_DEVICE);
    assert_int_equal(rec[4].result, LT_ERROR_NO_DEVICE);
    assert_int_equal(rec[5].op, LT_SERVO_OP_SPEED);
    assert_int_equal(rec[5].result, LT_ERROR_NO_DEVICE);
    assert_int_equal(rec[6].result, LT_ERROR_NO_DEVICE);  /* while removed */
    assert_int_equal(rec[7].op, LT_SERVO_OP_SPEED);       /* replay */
    assert_int_equal(rec[7].result, 0);
    assert_int_equal(rec[10].value, 6800);
    assert_int_equal(rec[10].result, 0);
    lt_servo_close(servo);
}

/* A stalled request is an I/O error on a device that is still there. */
static void
test_stall(void **state)
{
    fixture *f = *state;
    lt_servo *servo;
    int from;

    assert_int_equal(lt_servo_open("usb", NULL, &servo), 0);
    from = emu_log_len(&f->a);
    g_mutex_lock(&f->a.lock);
    f->a.stall_next = true;
    g_mutex_unlock(&f->a.lock);
    assert_int_equal(lt_servo_set_target(servo, 3, 6000), LT_ERROR_IO);
    assert_non_null(strstr(lt_last_error(), "request 0x85 (value 6000, "
                           "index 0x03) failed: Pipe error"));
    assert_int_equal(lt_servo_connected(servo), 1);
    emu_expect_vendor(&f->a, &from, 0x85, 6000, 3);
    assert_int_equal(lt_servo_set_target(servo, 3, 6000), 0);
    emu_expect_vendor(&f->a, &from, 0x85, 6000, 3);
    lt_servo_close(servo);
}

/* A caller's libusb context is used and left alone. */
static void
test_caller_context(void **state)
{
    fixture *f = *state;
    libusb_context *ctx;
    libusb_device **list;
    lt_servo_options opts;
    lt_servo *servo;
    int from;

    assert_int_equal(libusb_init(&ctx), 0);
    lt_servo_options_init(&opts);
    opts.usb_context = ctx;
    opts.timeout_ms = 100;
    assert_int_equal(lt_servo_open("usb:00012345", &opts, &servo), 0);
    from = emu_log_len(&f->a);
    assert_int_equal(lt_servo_set_target(servo, 4, 4800), 0);
    emu_expect_vendor(&f->a, &from, 0x85, 4800, 4);
    assert_int_equal(lt_servo_reopen(servo), 0);
    assert_int_equal(lt_servo_set_target(servo, 4, 5200), 0);
    emu_expect_vendor(&f->a, &from, 0x85, 5200, 4);
    lt_servo_close(servo);
    /* Still usable after the servo is gone. */
    assert_int_equal(libusb_get_device_list(ctx, &list), 1);
    libusb_free_device_list(list, 1);
    libusb_exit(ctx);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_environment, setup, teardown),
        cmocka_unit_test_setup_teardown(test_open_and_commands, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_pantilt_moves, setup, teardown),
        cmocka_unit_test_setup_teardown(test_select_by_serial, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_no_device, setup, teardown),
        cmocka_unit_test_setup_teardown(test_unplug_and_reconnect, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_stall, setup, teardown),
        cmocka_unit_test_setup_teardown(test_caller_context, setup, teardown),
    };

    /* Not umockdev_in_mock_environment(): it answers for the testbed in
     * place at its first call, and caches that answer. */
    if (!getenv("LD_PRELOAD") ||
        !strstr(getenv("LD_PRELOAD"), "libumockdev-preload")) {
        fprintf(stderr, "test-servo-usb: run me under umockdev-wrapper "
                "(LD_PRELOAD=libumockdev-preload.so.0), as meson test "
                "does\n");
        return 1;
    }
    return cmocka_run_group_tests(tests, NULL, NULL);
}

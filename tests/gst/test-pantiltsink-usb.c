/* Element tests of pantiltsink against Pololu Maestros that umockdev
 * emulates (../maestro-emu.h), through the real libusb: every control
 * transfer (request, channel in wIndex, value in quarter-microseconds) for
 * a target that moves off centre, a device unplugged while playing and
 * plugged back in, a stalled request, no device at all, and a Maestro
 * chosen by serial number among two.  Run under umockdev-wrapper, as
 * tests/gst/meson.build runs it.  The dry run, the serial controllers and
 * the properties are test-pantiltsink.c. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "gst-test.h"
#include "pantiltsink-sink.h"
#include "../maestro-emu.h"

static const gchar mini12[] = "Pololu Mini Maestro 12 (USB 1ffb:008a, serial "
    "00012345)";

typedef struct
{
  UMockdevTestbed *testbed;
  maestro_emu a, b;
} Fixture;

static int
usb_setup (void **state)
{
  Fixture *f = g_new0 (Fixture, 1);

  f->testbed = umockdev_testbed_new ();
  emu_init (&f->a, "/devices/pci0000:00/0000:00:14.0/usb1/1-2", 1, 5,
      0x008a, 12, "00012345",
      "Pololu Mini Maestro 12-Channel USB Servo Controller");
  emu_init (&f->b, "/devices/pci0000:00/0000:00:14.0/usb1/1-3", 1, 6,
      0x0089, 6, "00099999", "Pololu Micro Maestro 6-Servo Controller");
  *state = f;
  return 0;
}

static int
usb_teardown (void **state)
{
  Fixture *f = *state;

  g_clear_object (&f->testbed);
  emu_clear (&f->a);
  emu_clear (&f->b);
  g_free (f);
  return 0;
}

static void
test_usb_environment (void **state)
{
  (void) state;
  /* Without the preload library the tests would reach the real bus. */
  assert_true (umockdev_in_mock_environment ());
}

/* Every control transfer for a target that moves off centre: set target
 * (0x85) with the channel in wIndex and quarter-microseconds in wValue. */
static void
test_usb_commands (void **state)
{
  Fixture *f = *state;
  gint from;
  Sink s;

  emu_add (f->testbed, &f->a);
  sink_start (&s, "device", "usb", "pan-channel", 4, "tilt-channel", 11,
      "speed", 20, "acceleration", 3, NULL);
  from = 0;
  /* Speed (0x84, wIndex = channel) and acceleration (0x84, wIndex =
   * channel | 0x80) of each servo, then home. */
  emu_expect_vendor (&f->a, &from, 0x84, 20, 4);
  emu_expect_vendor (&f->a, &from, 0x84, 3, 0x84);
  emu_expect_vendor (&f->a, &from, 0x84, 20, 11);
  emu_expect_vendor (&f->a, &from, 0x84, 3, 0x8b);
  emu_expect_vendor (&f->a, &from, 0x85, 6000, 4);
  emu_expect_vendor (&f->a, &from, 0x85, 6000, 11);
  emu_expect_no_more (&f->a, from);

  push_at (&s, 600, 240);
  emu_expect_vendor (&f->a, &from, 0x85, 6200, 4);
  emu_expect_vendor (&f->a, &from, 0x85, 6000, 11);
  push_at (&s, 600, 240);
  emu_expect_vendor (&f->a, &from, 0x85, 6400, 4);
  emu_expect_vendor (&f->a, &from, 0x85, 6000, 11);
  push_at (&s, 600, 20);
  emu_expect_vendor (&f->a, &from, 0x85, 6600, 4);
  emu_expect_vendor (&f->a, &from, 0x85, 5800, 11);
  /* Inside the dead band, or no track: no transfer at all. */
  push_at (&s, 320, 240);
  push_at (&s, -1, -1);
  emu_expect_no_more (&f->a, from);
  assert_int_equal (f->a.target[4], 6600);
  assert_int_equal (f->a.target[11], 5800);
  assert_int_equal (f->a.speed[11], 20);
  assert_int_equal (f->a.accel[4], 3);
  /* The kernel's serial ports stay: no interface was claimed. */
  assert_int_equal (f->a.claims, 0);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, NULL), 0);
  sink_stop (&s);
  emu_expect_vendor (&f->a, &from, 0x85, 6000, 4);
  emu_expect_vendor (&f->a, &from, 0x85, 6000, 11);
  emu_expect_no_more (&f->a, from);
}

/* Unplugged while playing: a warning on the bus, buffers still accepted,
 * nothing sent while it is away; plugged back in: found at the next
 * attempt (once a second of running time), an info message, and commands
 * resume where the law is. */
static void
test_usb_unplug_and_replug (void **state)
{
  Fixture *f = *state;
  gint from, before, i;
  gchar *text, *want;
  Sink s;

  emu_add (f->testbed, &f->a);
  sink_start (&s, "device", "usb", NULL);
  push_at (&s, 600, 240);       /* frame 1 */
  from = 0;
  emu_expect_vendor (&f->a, &from, 0x85, 6000, 0);
  emu_expect_vendor (&f->a, &from, 0x85, 6000, 1);
  emu_expect_vendor (&f->a, &from, 0x85, 6200, 0);
  emu_expect_vendor (&f->a, &from, 0x85, 6000, 1);

  /* The cable goes: the next transfer fails with ENODEV, then the device
   * leaves sysfs. */
  emu_set_unplugged (&f->a, true);
  push_at (&s, 600, 240);       /* frame 2, 40 ms */
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, &text), 1);
  want = g_strdup_printf ("Lost the servo controller %s: ", mini12);
  assert_contains (text, want);
  assert_contains (text, "No such device");
  g_free (want);
  g_free (text);
  emu_remove (f->testbed, &f->a);
  before = emu_submits (&f->a);
  for (i = 3; i <= 27; i++)     /* an attempt at frame 27, in vain */
    push_at (&s, 600, 240);
  assert_int_equal (emu_submits (&f->a), before);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, NULL), 0);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_ERROR, NULL), 0);

  /* Back, after a power cycle. */
  emu_set_unplugged (&f->a, false);
  emu_add (f->testbed, &f->a);
  from = emu_log_len (&f->a);
  for (i = 28; i <= 51; i++)    /* no attempt before frame 52 */
    push_at (&s, 600, 240);
  emu_expect_no_more (&f->a, from);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_INFO, NULL), 0);
  push_at (&s, 600, 240);       /* frame 52 */
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_INFO, &text), 1);
  want = g_strdup_printf ("Reconnected to the servo controller %s.", mini12);
  assert_contains (text, want);
  g_free (want);
  g_free (text);
  /* Pan 10 when lost, one step further now. */
  emu_expect_vendor (&f->a, &from, 0x85, 6600, 0);
  emu_expect_vendor (&f->a, &from, 0x85, 6000, 1);
  push_at (&s, 600, 240);
  emu_expect_vendor (&f->a, &from, 0x85, 6800, 0);
  emu_expect_vendor (&f->a, &from, 0x85, 6000, 1);
  emu_expect_no_more (&f->a, from);
  assert_int_equal (f->a.target[0], 6800);
  sink_stop (&s);
  emu_expect_vendor (&f->a, &from, 0x85, 6000, 0);
  emu_expect_vendor (&f->a, &from, 0x85, 6000, 1);
}

/* A request the controller refuses is an I/O error, not a lost device:
 * one warning for a run of them, the next command goes out as usual. */
static void
test_usb_stall (void **state)
{
  Fixture *f = *state;
  gint from;
  gchar *text;
  Sink s;

  emu_add (f->testbed, &f->a);
  sink_start (&s, "device", "usb", NULL);
  from = emu_log_len (&f->a);
  g_mutex_lock (&f->a.lock);
  f->a.stall_next = true;
  g_mutex_unlock (&f->a.lock);
  push_at (&s, 600, 240);
  emu_expect_vendor (&f->a, &from, 0x85, 6200, 0);      /* stalled */
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, &text), 1);
  assert_contains (text, "Could not send a command to the servo "
      "controller Pololu Mini Maestro 12");
  assert_contains (text, "Pipe error");
  g_free (text);
  g_mutex_lock (&f->a.lock);
  f->a.stall_next = true;
  g_mutex_unlock (&f->a.lock);
  push_at (&s, 600, 240);
  emu_expect_vendor (&f->a, &from, 0x85, 6400, 0);      /* stalled again */
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, NULL), 0);
  push_at (&s, 600, 240);
  emu_expect_vendor (&f->a, &from, 0x85, 6600, 0);
  emu_expect_vendor (&f->a, &from, 0x85, 6000, 1);
  assert_int_equal (f->a.target[0], 6600);
  /* After a success, a new run of failures is reported again. */
  g_mutex_lock (&f->a.lock);
  f->a.stall_next = true;
  g_mutex_unlock (&f->a.lock);
  push_at (&s, 600, 240);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_WARNING, NULL), 1);
  assert_int_equal (pop_messages (s.bus, GST_MESSAGE_INFO, NULL), 0);
  sink_stop (&s);
}

static void
test_usb_no_device (void **state)
{
  Fixture *f = *state;

  expect_start_error ("No servo controller for device \"usb\": no Pololu "
      "Maestro (USB 1ffb:0089/008a/008b/008c) found.", "device", "usb",
      NULL);
  emu_add (f->testbed, &f->a);
  expect_start_error ("No servo controller for device \"usb:00099999\": no "
      "Pololu Maestro with serial number 00099999 found (found: 00012345)",
      "device", "usb:00099999", NULL);
  /* A channel the Maestro found does not have. */
  emu_add (f->testbed, &f->b);
  expect_start_error ("tilt-channel 6 is not a channel of Pololu Micro "
      "Maestro 6 (USB 1ffb:0089, serial 00099999), which has channels 0..5.",
      "device", "usb:00099999", "tilt-channel", 6, NULL);
  /* None of this reached a device. */
  emu_expect_no_more (&f->a, 0);
  emu_expect_no_more (&f->b, 0);
}

/* By serial number, among two; speed 0 (no limit); home-on-stop off sends
 * nothing at stop. */
static void
test_usb_by_serial (void **state)
{
  Fixture *f = *state;
  gint from = 0;
  Sink s;

  emu_add (f->testbed, &f->a);
  emu_add (f->testbed, &f->b);
  sink_start (&s, "device", "usb:00099999", "pan-channel", 5,
      "tilt-channel", 0, "home-on-stop", FALSE, "speed", 0, NULL);
  push_at (&s, 320, 479);
  sink_stop (&s);
  /* Speed 0, no limit, is sent; acceleration -1 is not. */
  emu_expect_vendor (&f->b, &from, 0x84, 0, 5);
  emu_expect_vendor (&f->b, &from, 0x84, 0, 0);
  emu_expect_vendor (&f->b, &from, 0x85, 6000, 5);
  emu_expect_vendor (&f->b, &from, 0x85, 6000, 0);
  emu_expect_vendor (&f->b, &from, 0x85, 6000, 5);
  emu_expect_vendor (&f->b, &from, 0x85, 6200, 0);
  emu_expect_no_more (&f->b, from);
  emu_expect_no_more (&f->a, 0);
}

int
main (void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test_setup_teardown (test_usb_environment, usb_setup,
        usb_teardown),
    cmocka_unit_test_setup_teardown (test_usb_commands, usb_setup,
        usb_teardown),
    cmocka_unit_test_setup_teardown (test_usb_unplug_and_replug,
        usb_setup, usb_teardown),
    cmocka_unit_test_setup_teardown (test_usb_stall, usb_setup,
        usb_teardown),
    cmocka_unit_test_setup_teardown (test_usb_no_device, usb_setup,
        usb_teardown),
    cmocka_unit_test_setup_teardown (test_usb_by_serial, usb_setup,
        usb_teardown),
    cmocka_unit_test (test_no_glib_criticals),
  };

  /* Not umockdev_in_mock_environment(): it answers for the testbed in
   * place at its first call, and caches that answer. */
  if (!g_getenv ("LD_PRELOAD") ||
      !strstr (g_getenv ("LD_PRELOAD"), "libumockdev-preload")) {
    fprintf (stderr, "test-pantiltsink-usb: run me under "
        "umockdev-wrapper, as meson test does\n");
    return 1;
  }
  gt_init ("pantiltsink");
  return cmocka_run_group_tests_name ("pantiltsink-usb", tests, NULL, NULL);
}

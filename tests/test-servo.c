/* Tests of the servo layer without USB: the protocol encoders, device
 * strings, the Maestro-compact and SSC-32 backends byte for byte through
 * real pseudo-terminals (the library opens the pty's slave by path and
 * configures it; the test reads the master, as the controller would), a
 * port that goes away and comes back, the caller's io functions, the dry
 * run and its log, and the argument checks. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

#include <cmocka.h>

#include <libtrack/libtrack.h>
#include <libtrack/lt-servo.h>
#include "lt-servo-config.h"

/* ---- Pseudo-terminals ----------------------------------------------- */

typedef struct {
    int master;
    char slave[64];
} pty;

static void
pty_open(pty *p)
{
    p->master = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    assert_true(p->master >= 0);
    assert_int_equal(grantpt(p->master), 0);
    assert_int_equal(unlockpt(p->master), 0);
    assert_int_equal(ptsname_r(p->master, p->slave, sizeof p->slave), 0);
}

static void
pty_close(pty *p)
{
    if (p->master >= 0)
        close(p->master);
    p->master = -1;
}

/* Reads exactly n bytes from the master.  The pty moves bytes from slave
 * to master in a kernel worker, so wait for them (the bound only guards
 * against a hang; nothing here measures time). */
static void
pty_read(pty *p, uint8_t *buf, size_t n)
{
    size_t got = 0;

    while (got < n) {
        struct pollfd pfd = { .fd = p->master, .events = POLLIN };
        ssize_t r;

        assert_int_equal(poll(&pfd, 1, 5000), 1);
        r = read(p->master, buf + got, n - got);
        assert_true(r > 0);
        got += (size_t)r;
    }
}

/* The next bytes on the master are exactly want (n of them).  Checking
 * the bytes of a later command this way also proves that nothing was
 * sent in between. */
static void
expect_bytes(pty *p, const uint8_t *want, size_t n)
{
    uint8_t got[512];

    assert_true(n <= sizeof got);
    pty_read(p, got, n);
    assert_memory_equal(got, want, n);
}

static void
expect_text(pty *p, const char *want)
{
    expect_bytes(p, (const uint8_t *)want, strlen(want));
}

static char device_buf[160];

static const char *
device(const char *kind, const char *path, const char *suffix)
{
    snprintf(device_buf, sizeof device_buf, "%s:%s%s", kind, path, suffix);
    return device_buf;
}

/* ---- Encoders --------------------------------------------------------- */

static void
test_maestro_encode(void **state)
{
    uint8_t b[8];

    (void)state;
    /* The User's Guide's example: channel 2 to 1500 us. */
    assert_int_equal(lt_maestro_encode_target(b, 4, 2, 6000), 4);
    assert_memory_equal(b, ((uint8_t[]){ 0x84, 0x02, 0x70, 0x2e }), 4);
    assert_int_equal(lt_maestro_encode_target(b, 8, 23, 16383), 4);
    assert_memory_equal(b, ((uint8_t[]){ 0x84, 23, 0x7f, 0x7f }), 4);
    assert_int_equal(lt_maestro_encode_target(b, 4, 0, 0), 4);
    assert_memory_equal(b, ((uint8_t[]){ 0x84, 0, 0, 0 }), 4);
    assert_int_equal(lt_maestro_encode_target(b, 4, 1, 128), 4);
    assert_memory_equal(b, ((uint8_t[]){ 0x84, 1, 0, 1 }), 4);
    /* And its Set Speed example: channel 5, speed 140. */
    assert_int_equal(lt_maestro_encode_speed(b, 4, 5, 140), 4);
    assert_memory_equal(b, ((uint8_t[]){ 0x87, 0x05, 0x0c, 0x01 }), 4);
    assert_int_equal(lt_maestro_encode_speed(b, 4, 0, 16383), 4);
    assert_memory_equal(b, ((uint8_t[]){ 0x87, 0, 0x7f, 0x7f }), 4);
    assert_int_equal(lt_maestro_encode_accel(b, 4, 3, 255), 4);
    assert_memory_equal(b, ((uint8_t[]){ 0x89, 3, 0x7f, 0x01 }), 4);

    /* Every target round-trips, and data bytes keep their top bit clear. */
    for (int t = 0; t <= LT_SERVO_TARGET_MAX; t++) {
        assert_int_equal(lt_maestro_encode_target(b, 4, t % 24, t), 4);
        assert_int_equal(b[0], 0x84);
        assert_int_equal(b[1], t % 24);
        assert_true(b[2] < 0x80 && b[3] < 0x80);
        assert_int_equal(b[2] | b[3] << 7, t);
    }

    /* Refusals leave the buffer alone. */
    memset(b, 0xaa, sizeof b);
    assert_int_equal(lt_maestro_encode_target(b, 4, 0, 16384),
                     LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_maestro_encode_target: target "
                        "16384 is outside 0..16383");
    assert_int_equal(lt_maestro_encode_target(b, 4, 0, -1), LT_ERROR_RANGE);
    assert_int_equal(lt_maestro_encode_target(b, 4, 24, 6000),
                     LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_maestro_encode_target: channel "
                        "24 is outside 0..23");
    assert_int_equal(lt_maestro_encode_target(b, 4, -1, 6000),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_maestro_encode_target(b, 3, 0, 6000), LT_ERROR_SIZE);
    assert_int_equal(lt_maestro_encode_speed(b, 4, 0, 16384),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_maestro_encode_accel(b, 4, 0, 256), LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_maestro_encode_accel: "
                        "acceleration 256 is outside 0..255");
    for (size_t i = 0; i < sizeof b; i++)
        assert_int_equal(b[i], 0xaa);
    assert_int_equal(lt_maestro_encode_target(NULL, 4, 0, 0), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(),
                        "lt_maestro_encode_target: buf is NULL");
}

static void
test_maestro_usb_encode(void **state)
{
    lt_usb_control c;

    (void)state;
    assert_int_equal(lt_maestro_usb_target(&c, 3, 6000), 0);
    assert_int_equal(c.request_type, 0x40);
    assert_int_equal(c.request, 0x85);
    assert_int_equal(c.value, 6000);
    assert_int_equal(c.index, 3);
    assert_int_equal(c.length, 0);
    assert_int_equal(lt_maestro_usb_speed(&c, 5, 140), 0);
    assert_int_equal(c.request_type, 0x40);
    assert_int_equal(c.request, 0x84);
    assert_int_equal(c.value, 140);
    assert_int_equal(c.index, 5);
    assert_int_equal(lt_maestro_usb_accel(&c, 5, 4), 0);
    assert_int_equal(c.request, 0x84);
    assert_int_equal(c.value, 4);
    assert_int_equal(c.index, 0x85);
    assert_int_equal(lt_maestro_usb_accel(&c, 23, 255), 0);
    assert_int_equal(c.index, 0x97);
    assert_int_equal(lt_maestro_usb_target(&c, 0, 16383), 0);
    assert_int_equal(c.value, 16383);

    assert_int_equal(lt_maestro_usb_target(&c, 0, 16384), LT_ERROR_RANGE);
    assert_int_equal(lt_maestro_usb_target(&c, 24, 0), LT_ERROR_RANGE);
    assert_int_equal(lt_maestro_usb_speed(&c, 0, -1), LT_ERROR_RANGE);
    assert_int_equal(lt_maestro_usb_accel(&c, 0, 256), LT_ERROR_RANGE);
    assert_int_equal(lt_maestro_usb_target(NULL, 0, 0), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_maestro_usb_target: out is NULL");
}

static void
test_ssc32_encode(void **state)
{
    char b[64];
    int ch[3] = { 0, 1, 31 }, us[3] = { 1500, 1750, 2500 };
    int sp[3] = { 0, 500, 65535 };

    (void)state;
    assert_int_equal(lt_ssc32_encode_move(b, sizeof b, 1, &ch[1], &us[0],
                                          NULL), 8);
    assert_string_equal(b, "#1P1500\r");
    assert_int_equal(lt_ssc32_encode_move(b, sizeof b, 2, ch, us, sp), 19);
    assert_string_equal(b, "#0P1500#1P1750S500\r");
    assert_int_equal(lt_ssc32_encode_move(b, sizeof b, 3, ch, us, sp), 33);
    assert_string_equal(b, "#0P1500#1P1750S500#31P2500S65535\r");
    /* The documented worst case for one servo fits LT_SSC32_MOVE_SIZE. */
    assert_int_equal(lt_ssc32_encode_move(b, LT_SSC32_MOVE_SIZE, 1, &ch[2],
                                          &us[2], &sp[2]),
                     LT_SSC32_MOVE_SIZE - 1);
    assert_string_equal(b, "#31P2500S65535\r");
    us[0] = 500;
    assert_int_equal(lt_ssc32_encode_move(b, 9, 1, ch, us, NULL), 7);
    assert_string_equal(b, "#0P500\r");

    /* Too small by one: an empty string and an error. */
    assert_int_equal(lt_ssc32_encode_move(b, 7, 1, ch, us, NULL),
                     LT_ERROR_SIZE);
    assert_string_equal(b, "");
    assert_int_equal(lt_ssc32_encode_move(b, 8, 1, ch, us, NULL), 7);

    us[0] = 499;
    assert_int_equal(lt_ssc32_encode_move(b, sizeof b, 1, ch, us, NULL),
                     LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_ssc32_encode_move: pulse_us[0] "
                        "499 is outside 500..2500 us");
    us[0] = 2501;
    assert_int_equal(lt_ssc32_encode_move(b, sizeof b, 1, ch, us, NULL),
                     LT_ERROR_RANGE);
    us[0] = 1500;
    ch[0] = 32;
    assert_int_equal(lt_ssc32_encode_move(b, sizeof b, 1, ch, us, NULL),
                     LT_ERROR_RANGE);
    ch[0] = 0;
    sp[1] = 65536;
    assert_int_equal(lt_ssc32_encode_move(b, sizeof b, 2, ch, us, sp),
                     LT_ERROR_RANGE);
    assert_string_equal(b, "");
    assert_int_equal(lt_ssc32_encode_move(b, sizeof b, 0, ch, us, NULL),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_ssc32_encode_move(b, sizeof b, 33, ch, us, NULL),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_ssc32_encode_move(NULL, 8, 1, ch, us, NULL),
                     LT_ERROR_NULL);
    assert_int_equal(lt_ssc32_encode_move(b, 8, 1, NULL, us, NULL),
                     LT_ERROR_NULL);
    assert_int_equal(lt_ssc32_encode_move(b, 8, 1, ch, NULL, NULL),
                     LT_ERROR_NULL);
    assert_string_equal(lt_last_error(),
                        "lt_ssc32_encode_move: pulse_us is NULL");
}

/* ---- Device strings ----------------------------------------------- */

static void
test_parse(void **state)
{
    static const struct {
        const char *device;
        lt_servo_kind kind;
        const char *path, *serial;
        int baud;
    } good[] = {
        { "dry-run", LT_SERVO_DRY_RUN, "", "", 0 },
        { "usb", LT_SERVO_MAESTRO_USB, "", "", 0 },
        { "usb:00012345", LT_SERVO_MAESTRO_USB, "", "00012345", 0 },
        { "maestro:/dev/ttyACM0", LT_SERVO_MAESTRO_SERIAL, "/dev/ttyACM0",
          "", 9600 },
        { "maestro:/dev/ttyAMA0@115200", LT_SERVO_MAESTRO_SERIAL,
          "/dev/ttyAMA0", "", 115200 },
        { "ssc32:/dev/ttyUSB0", LT_SERVO_SSC32, "/dev/ttyUSB0", "", 9600 },
        { "ssc32:/dev/serial/by-id/usb-FTDI_FT232R-if00-port0@38400",
          LT_SERVO_SSC32, "/dev/serial/by-id/usb-FTDI_FT232R-if00-port0", "",
          38400 },
        { "ssc32:/dev/a@b@2400", LT_SERVO_SSC32, "/dev/a@b", "", 2400 },
        { "maestro:/x@1200", LT_SERVO_MAESTRO_SERIAL, "/x", "", 1200 },
        { "maestro:/x@230400", LT_SERVO_MAESTRO_SERIAL, "/x", "", 230400 },
    };
    static const struct {
        const char *device;
        const char *message;  /* a part of it */
    } bad[] = {
        { "", "unknown device \"\"; use usb, usb:SERIAL, "
              "maestro:/dev/ttyACM0, ssc32:/dev/ttyUSB0 (a path may end in "
              "@BAUD) or dry-run" },
        { "dryrun", "unknown device \"dryrun\"; use usb, usb:SERIAL" },
        { "USB", "unknown device \"USB\"" },
        { " usb", "unknown device" },
        { "usb ", "unknown device" },
        { "usb:", "needs a serial number" },
        { "usb:0001 2345", "has a space or non-ASCII character at 4" },
        { "maestro:", "names no serial port" },
        { "maestro:ttyACM0", "is not an absolute path" },
        { "ssc32:/dev/ttyUSB0@", "ends in '@' with no baud rate" },
        { "ssc32:/dev/ttyUSB0@fast", "baud rate \"fast\" in" },
        { "ssc32:/dev/ttyUSB0@9601", "baud rate 9601 is not one of 1200, " },
        { "ssc32:/dev/ttyUSB0@99999999999", "is not a number" },
        { "ssc32:@9600", "names no serial port" },
        { "maestro:/dev/tty\tACM0", "control character at byte 8" },
        { "serial:/dev/ttyACM0", "unknown device" },
    };
    lt_servo_spec spec;
    char longpath[400];

    (void)state;
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        memset(&spec, 0x55, sizeof spec);
        assert_int_equal(lt_servo_parse(good[i].device, &spec), 0);
        assert_int_equal(spec.kind, good[i].kind);
        assert_string_equal(spec.path, good[i].path);
        assert_string_equal(spec.usb_serial, good[i].serial);
        assert_int_equal(spec.baud, good[i].baud);
    }
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        memset(&spec, 0x55, sizeof spec);
        assert_int_equal(lt_servo_parse(bad[i].device, &spec),
                         LT_ERROR_PARSE);
        if (!strstr(lt_last_error(), bad[i].message))
            fail_msg("\"%s\": message \"%s\" lacks \"%s\"", bad[i].device,
                     lt_last_error(), bad[i].message);
        assert_non_null(strstr(lt_last_error(), "lt_servo_parse: "));
        /* Zeroed on error. */
        assert_int_equal(spec.kind, 0);
        assert_int_equal(spec.path[0], 0);
        assert_int_equal(spec.baud, 0);
    }
    memset(longpath, 'a', sizeof longpath);
    memcpy(longpath, "maestro:/", 9);
    longpath[8 + LT_SERVO_PATH_MAX] = '\0';   /* a 256-byte path */
    assert_int_equal(lt_servo_parse(longpath, &spec), LT_ERROR_PARSE);
    assert_non_null(strstr(lt_last_error(), "longer than 255"));
    longpath[8 + LT_SERVO_PATH_MAX - 1] = '\0';
    assert_int_equal(lt_servo_parse(longpath, &spec), 0);
    assert_int_equal(strlen(spec.path), LT_SERVO_PATH_MAX - 1);

    assert_int_equal(lt_servo_parse(NULL, &spec), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_servo_parse: device is NULL");
    assert_int_equal(lt_servo_parse("usb", NULL), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_servo_parse: spec is NULL");
}

/* ---- The Maestro on a serial port --------------------------------- */

static void
check_raw_termios(const char *path, speed_t speed)
{
    struct termios t;
    int fd = open(path, O_RDWR | O_NOCTTY);

    assert_true(fd >= 0);
    assert_int_equal(tcgetattr(fd, &t), 0);
    close(fd);
    assert_int_equal(cfgetospeed(&t), speed);
    assert_int_equal(cfgetispeed(&t), speed);
    assert_int_equal(t.c_cflag & CSIZE, CS8);
    assert_int_equal(t.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0);
    assert_true(t.c_cflag & CLOCAL);
    assert_true(t.c_cflag & CREAD);
    assert_int_equal(t.c_lflag & (ICANON | ECHO | ISIG | IEXTEN), 0);
    assert_int_equal(t.c_oflag & OPOST, 0);
    assert_int_equal(t.c_iflag & (IXON | IXOFF | ICRNL | INLCR | ISTRIP), 0);
}

static void
test_maestro_serial(void **state)
{
    pty p;
    lt_servo *servo;
    lt_servo_record rec[16];
    int ch[2] = { 0, 1 }, tgt[2] = { 6200, 5800 };

    (void)state;
    pty_open(&p);
    assert_int_equal(lt_servo_open(device("maestro", p.slave, ""), NULL,
                                   &servo), 0);
    check_raw_termios(p.slave, B9600);
    assert_int_equal(lt_servo_kind_of(servo), LT_SERVO_MAESTRO_SERIAL);
    assert_int_equal(lt_servo_channels(servo), 24);
    {
        char want[160];

        snprintf(want, sizeof want, "Pololu Maestro, compact protocol on %s "
                 "at 9600 baud", p.slave);
        assert_string_equal(lt_servo_name(servo), want);
    }

    assert_int_equal(lt_servo_set_target(servo, 0, 6000), 0);
    expect_bytes(&p, (uint8_t[]){ 0x84, 0x00, 0x70, 0x2e }, 4);
    /* 10 = '\n' in the low byte and 13 = '\r' as a channel: a port left
     * cooked would turn them into "\r\n" or drop them. */
    assert_int_equal(lt_servo_set_target(servo, 13, 10), 0);
    expect_bytes(&p, (uint8_t[]){ 0x84, 0x0d, 0x0a, 0x00 }, 4);
    assert_int_equal(lt_servo_set_target(servo, 17, 0x11 | 0x13 << 7), 0);
    expect_bytes(&p, (uint8_t[]){ 0x84, 0x11, 0x11, 0x13 }, 4);  /* ^Q ^S */
    assert_int_equal(lt_servo_set_speed(servo, 5, 140), 0);
    expect_bytes(&p, (uint8_t[]){ 0x87, 0x05, 0x0c, 0x01 }, 4);
    assert_int_equal(lt_servo_set_accel(servo, 5, 3), 0);
    expect_bytes(&p, (uint8_t[]){ 0x89, 0x05, 0x03, 0x00 }, 4);
    /* Pan and tilt in one write. */
    assert_int_equal(lt_servo_set_targets(servo, 2, ch, tgt), 0);
    expect_bytes(&p, (uint8_t[]){ 0x84, 0, 0x38, 0x30, 0x84, 1, 0x28, 0x2d },
                 8);

    /* Refused: nothing sent, so the next bytes are the next command's. */
    assert_int_equal(lt_servo_set_target(servo, 0, 16384), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_target(servo, 24, 6000), LT_ERROR_RANGE);
    assert_non_null(strstr(lt_last_error(), "lt_servo_set_target: channel "
                           "24 is outside 0..23"));
    tgt[1] = -5;
    assert_int_equal(lt_servo_set_targets(servo, 2, ch, tgt),
                     LT_ERROR_RANGE);
    assert_non_null(strstr(lt_last_error(), "target -5 of channel 1 is "
                           "outside 0..16383 quarter-microseconds"));
    assert_int_equal(lt_servo_set_speed(servo, 0, 16384), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_accel(servo, 0, 256), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_target(servo, 23, 16383), 0);
    expect_bytes(&p, (uint8_t[]){ 0x84, 23, 0x7f, 0x7f }, 4);

    assert_int_equal(lt_servo_log_read(servo, rec, 16), 8);
    assert_int_equal(rec[3].op, LT_SERVO_OP_SPEED);
    assert_int_equal(rec[3].value, 140);
    assert_int_equal(rec[5].channel, 0);
    assert_int_equal(rec[6].channel, 1);
    assert_int_equal(rec[6].value, 5800);
    assert_int_equal(rec[7].value, 16383);
    lt_servo_close(servo);
    pty_close(&p);

    /* Another rate. */
    pty_open(&p);
    assert_int_equal(lt_servo_open(device("maestro", p.slave, "@115200"),
                                   NULL, &servo), 0);
    check_raw_termios(p.slave, B115200);
    lt_servo_close(servo);
    pty_close(&p);
}

/* ---- The SSC-32 ------------------------------------------------------- */

static void
test_ssc32_serial(void **state)
{
    pty p;
    lt_servo *servo;
    int min, max, ch[2] = { 0, 16 }, tgt[2] = { 6000, 8000 };

    (void)state;
    pty_open(&p);
    assert_int_equal(lt_servo_open(device("ssc32", p.slave, "@115200"), NULL,
                                   &servo), 0);
    check_raw_termios(p.slave, B115200);
    assert_int_equal(lt_servo_kind_of(servo), LT_SERVO_SSC32);
    assert_int_equal(lt_servo_channels(servo), 32);
    assert_int_equal(lt_servo_target_range(servo, &min, &max), 0);
    assert_int_equal(min, 2000);
    assert_int_equal(max, 10000);

    assert_int_equal(lt_servo_set_target(servo, 5, 6000), 0);
    expect_text(&p, "#5P1500\r");
    /* Quarter-microseconds round to the nearest microsecond, halves up. */
    assert_int_equal(lt_servo_set_target(servo, 5, 6001), 0);
    expect_text(&p, "#5P1500\r");
    assert_int_equal(lt_servo_set_target(servo, 5, 6002), 0);
    expect_text(&p, "#5P1501\r");
    assert_int_equal(lt_servo_set_target(servo, 31, 10000), 0);
    expect_text(&p, "#31P2500\r");
    assert_int_equal(lt_servo_set_target(servo, 0, 2000), 0);
    expect_text(&p, "#0P500\r");

    /* A speed goes with each later move of its channel, 25 us/s a unit;
     * setting it sends nothing by itself. */
    assert_int_equal(lt_servo_set_speed(servo, 16, 30), 0);
    assert_int_equal(lt_servo_set_targets(servo, 2, ch, tgt), 0);
    expect_text(&p, "#0P1500#16P2000S750\r");
    assert_int_equal(lt_servo_set_speed(servo, 16, 2621), 0);
    assert_int_equal(lt_servo_set_target(servo, 16, 7000), 0);
    expect_text(&p, "#16P1750S65525\r");
    assert_int_equal(lt_servo_set_speed(servo, 16, 2622), LT_ERROR_RANGE);
    assert_non_null(strstr(lt_last_error(), "speed 2622 is outside 0..2621"));
    assert_int_equal(lt_servo_set_speed(servo, 16, 0), 0);
    assert_int_equal(lt_servo_set_target(servo, 16, 7000), 0);
    expect_text(&p, "#16P1750\r");

    /* No acceleration limit on this controller. */
    assert_int_equal(lt_servo_set_accel(servo, 3, 0), 0);
    assert_int_equal(lt_servo_set_accel(servo, 3, 5), LT_ERROR_NOT_SUPPORTED);
    assert_non_null(strstr(lt_last_error(), "has no acceleration limit"));

    /* Out of the SSC-32's 500..2500 us, though a Maestro would take it. */
    assert_int_equal(lt_servo_set_target(servo, 0, 1999), LT_ERROR_RANGE);
    assert_non_null(strstr(lt_last_error(), "target 1999 of channel 0 is "
                           "outside 2000..10000"));
    assert_int_equal(lt_servo_set_target(servo, 0, 10001), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_target(servo, 0, 0), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_target(servo, 32, 6000), LT_ERROR_RANGE);
    tgt[0] = 1000;
    assert_int_equal(lt_servo_set_targets(servo, 2, ch, tgt),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_target(servo, 1, 4000), 0);
    expect_text(&p, "#1P1000\r");
    lt_servo_close(servo);
    pty_close(&p);
}

/* ---- A port that goes away and comes back ------------------------- */

typedef struct {
    char dir[64];
    char link[96];
} by_id;

/* A stable name for a changing pty, as udev's /dev/serial/by-id gives a
 * stable name for a USB serial port that comes back with a new number. */
static void
link_to(by_id *b, const char *target)
{
    unlink(b->link);
    if (target)
        assert_int_equal(symlink(target, b->link), 0);
}

static void
test_serial_lost_and_back(void **state)
{
    by_id b;
    pty p;
    lt_servo *servo;
    lt_servo_record rec[16];
    char want[200];

    (void)state;
    snprintf(b.dir, sizeof b.dir, "/tmp/lt-servo-XXXXXX");
    assert_non_null(mkdtemp(b.dir));
    snprintf(b.link, sizeof b.link, "%s/ttyACM0", b.dir);
    pty_open(&p);
    link_to(&b, p.slave);

    assert_int_equal(lt_servo_open(device("maestro", b.link, ""), NULL,
                                   &servo), 0);
    assert_int_equal(lt_servo_set_speed(servo, 0, 20), 0);
    expect_bytes(&p, (uint8_t[]){ 0x87, 0, 20, 0 }, 4);
    assert_int_equal(lt_servo_set_target(servo, 0, 6000), 0);
    expect_bytes(&p, (uint8_t[]){ 0x84, 0, 0x70, 0x2e }, 4);

    /* The controller goes (the master side closes: writes fail EIO). */
    pty_close(&p);
    link_to(&b, NULL);
    assert_int_equal(lt_servo_set_target(servo, 0, 6200), LT_ERROR_NO_DEVICE);
    snprintf(want, sizeof want, "lt_servo_set_target: writing to %s: "
             "Input/output error", b.link);
    assert_string_equal(lt_last_error(), want);
    assert_int_equal(lt_servo_connected(servo), 0);
    assert_int_equal(lt_servo_set_target(servo, 0, 6200), LT_ERROR_NO_DEVICE);
    assert_non_null(strstr(lt_last_error(), "was disconnected; "
                           "lt_servo_reopen() connects again"));
    assert_int_equal(lt_servo_set_accel(servo, 1, 7), LT_ERROR_NO_DEVICE);

    assert_int_equal(lt_servo_reopen(servo), LT_ERROR_NO_DEVICE);
    snprintf(want, sizeof want, "lt_servo_reopen: cannot open %s (Maestro): "
             "No such file or directory", b.link);
    assert_string_equal(lt_last_error(), want);

    /* It comes back under its stable name; the settings follow it. */
    pty_open(&p);
    link_to(&b, p.slave);
    assert_int_equal(lt_servo_reopen(servo), 0);
    assert_int_equal(lt_servo_connected(servo), 1);
    expect_bytes(&p, (uint8_t[]){ 0x87, 0, 20, 0, 0x89, 1, 7, 0 }, 8);
    assert_int_equal(lt_servo_set_target(servo, 0, 6200), 0);
    expect_bytes(&p, (uint8_t[]){ 0x84, 0, 0x38, 0x30 }, 4);

    assert_int_equal(lt_servo_log_read(servo, rec, 16), 8);
    assert_int_equal(rec[2].result, LT_ERROR_NO_DEVICE);
    assert_int_equal(rec[3].result, LT_ERROR_NO_DEVICE);
    assert_int_equal(rec[4].op, LT_SERVO_OP_ACCEL);
    assert_int_equal(rec[5].op, LT_SERVO_OP_SPEED);
    assert_int_equal(rec[5].result, 0);
    assert_int_equal(rec[6].op, LT_SERVO_OP_ACCEL);
    assert_int_equal(rec[6].result, 0);
    assert_int_equal(rec[7].value, 6200);
    lt_servo_close(servo);
    pty_close(&p);
    link_to(&b, NULL);
    rmdir(b.dir);
}

/* A port that takes no data: the write gives up after the timeout rather
 * than blocking the caller, and the servo stays connected. */
static void
test_serial_timeout(void **state)
{
    pty p;
    lt_servo_options opts;
    lt_servo *servo;
    int slave;

    (void)state;
    pty_open(&p);
    lt_servo_options_init(&opts);
    opts.timeout_ms = 20;
    assert_int_equal(lt_servo_open(device("maestro", p.slave, ""), &opts,
                                   &servo), 0);
    /* Output stopped, as a flow-controlled port would be. */
    slave = open(p.slave, O_RDWR | O_NOCTTY);
    assert_true(slave >= 0);
    assert_int_equal(tcflow(slave, TCOOFF), 0);
    assert_int_equal(lt_servo_set_target(servo, 0, 6000), LT_ERROR_IO);
    assert_non_null(strstr(lt_last_error(), "timed out after 20 ms with 0 "
                           "of 4 bytes sent"));
    assert_int_equal(lt_servo_connected(servo), 1);
    assert_int_equal(tcflow(slave, TCOON), 0);
    assert_int_equal(lt_servo_set_target(servo, 0, 6004), 0);
    expect_bytes(&p, (uint8_t[]){ 0x84, 0, 0x74, 0x2e }, 4);
    close(slave);
    lt_servo_close(servo);
    pty_close(&p);
}

static void
test_serial_open_errors(void **state)
{
    lt_servo *servo = (lt_servo *)&servo;

    (void)state;
    assert_int_equal(lt_servo_open("maestro:/nonexistent/ttyACM0", NULL,
                                   &servo), LT_ERROR_NO_DEVICE);
    assert_null(servo);
    assert_string_equal(lt_last_error(), "lt_servo_open: cannot open "
                        "/nonexistent/ttyACM0 (Maestro): No such file or "
                        "directory");
    assert_int_equal(lt_servo_open("ssc32:/dev/null", NULL, &servo),
                     LT_ERROR_NO_DEVICE);
    assert_string_equal(lt_last_error(), "lt_servo_open: /dev/null (SSC-32) "
                        "is not a serial port: Inappropriate ioctl for "
                        "device");
    assert_int_equal(lt_servo_open("ssc32:/dev/ttyUSB0@9601", NULL, &servo),
                     LT_ERROR_PARSE);
}

/* ---- The caller's io functions -------------------------------------- */

typedef struct {
    int opens, closes, last_fd, fail_with;
    char path[96];
} io_calls;

static int
counting_open(const char *path, int flags, void *user_data)
{
    io_calls *c = user_data;
    int fd;

    c->opens++;
    snprintf(c->path, sizeof c->path, "%s", path);
    if (c->fail_with)
        return -c->fail_with;
    /* The flags asked for: no controlling tty, non-blocking. */
    assert_true(flags & O_NOCTTY);
    assert_true(flags & O_NONBLOCK);
    /* A helper may drop O_NONBLOCK; the servo sets it again. */
    fd = open(path, flags & ~O_NONBLOCK);
    c->last_fd = fd;
    return fd < 0 ? -errno : fd;
}

static void
counting_close(int fd, void *user_data)
{
    io_calls *c = user_data;

    c->closes++;
    assert_int_equal(fd, c->last_fd);
    close(fd);
}

static void
test_io_functions(void **state)
{
    static const lt_servo_io io = { counting_open, counting_close };
    io_calls calls = { 0 };
    lt_servo_options opts;
    lt_servo *servo;
    pty p;

    (void)state;
    pty_open(&p);
    lt_servo_options_init(&opts);
    opts.io = &io;
    opts.user_data = &calls;
    assert_int_equal(lt_servo_open(device("ssc32", p.slave, ""), &opts,
                                   &servo), 0);
    assert_int_equal(calls.opens, 1);
    assert_string_equal(calls.path, p.slave);
    assert_true(fcntl(calls.last_fd, F_GETFL) & O_NONBLOCK);
    assert_int_equal(lt_servo_set_target(servo, 2, 6000), 0);
    expect_text(&p, "#2P1500\r");
    assert_int_equal(lt_servo_reopen(servo), 0);
    assert_int_equal(calls.opens, 2);
    assert_int_equal(calls.closes, 1);
    assert_int_equal(lt_servo_set_target(servo, 2, 7000), 0);
    expect_text(&p, "#2P1750\r");
    lt_servo_close(servo);
    assert_int_equal(calls.closes, 2);

    calls.fail_with = EACCES;
    assert_int_equal(lt_servo_open(device("maestro", p.slave, ""), &opts,
                                   &servo), LT_ERROR_NO_DEVICE);
    assert_non_null(strstr(lt_last_error(), "Permission denied; is the user "
                           "in the dialout group?"));
    assert_int_equal(calls.closes, 2);
    pty_close(&p);
}

/* ---- The dry run and the log ---------------------------------------- */

static void
test_dry_run(void **state)
{
    lt_servo_options opts;
    lt_servo *servo;
    lt_servo_record rec[8];
    int ch[2] = { 0, 31 }, tgt[2] = { 0, 16383 }, min, max;

    (void)state;
    assert_int_equal(lt_servo_open("dry-run", NULL, &servo), 0);
    assert_string_equal(lt_servo_name(servo), "dry run (sends nothing)");
    assert_int_equal(lt_servo_kind_of(servo), LT_SERVO_DRY_RUN);
    assert_int_equal(lt_servo_channels(servo), 32);
    assert_int_equal(lt_servo_target_range(servo, &min, &max), 0);
    assert_int_equal(min, 0);
    assert_int_equal(max, 16383);
    assert_int_equal(lt_servo_target_range(servo, NULL, NULL), 0);
    assert_int_equal(lt_servo_set_target(servo, 3, 6000), 0);
    assert_int_equal(lt_servo_set_speed(servo, 3, 100), 0);
    assert_int_equal(lt_servo_set_accel(servo, 3, 9), 0);
    assert_int_equal(lt_servo_set_targets(servo, 2, ch, tgt), 0);
    /* Range checks as for a real controller; refused commands are not
     * logged. */
    assert_int_equal(lt_servo_set_target(servo, 32, 6000), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_target(servo, 0, 16384), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_reopen(servo), 0);   /* replays speed, accel */

    assert_int_equal(lt_servo_log_read(servo, rec, 8), 7);
    assert_int_equal(rec[0].op, LT_SERVO_OP_TARGET);
    assert_int_equal(rec[0].channel, 3);
    assert_int_equal(rec[0].value, 6000);
    assert_int_equal(rec[1].op, LT_SERVO_OP_SPEED);
    assert_int_equal(rec[1].value, 100);
    assert_int_equal(rec[2].op, LT_SERVO_OP_ACCEL);
    assert_int_equal(rec[2].value, 9);
    assert_int_equal(rec[3].channel, 0);
    assert_int_equal(rec[3].value, 0);
    assert_int_equal(rec[4].channel, 31);
    assert_int_equal(rec[4].value, 16383);
    assert_int_equal(rec[5].op, LT_SERVO_OP_SPEED);
    assert_int_equal(rec[6].op, LT_SERVO_OP_ACCEL);
    for (int i = 0; i < 7; i++) {
        assert_int_equal(rec[i].seq, (uint64_t)i);
        assert_int_equal(rec[i].result, 0);
    }
    /* max limits the copy to the oldest ones. */
    assert_int_equal(lt_servo_log_read(servo, rec, 2), 2);
    assert_int_equal(rec[1].seq, 1);
    assert_int_equal(lt_servo_log_read(servo, NULL, 0), 0);
    lt_servo_log_clear(servo);
    assert_int_equal(lt_servo_log_read(servo, rec, 8), 0);
    assert_int_equal(lt_servo_set_target(servo, 1, 1), 0);
    assert_int_equal(lt_servo_log_read(servo, rec, 8), 1);
    assert_int_equal(rec[0].seq, 7);
    lt_servo_close(servo);

    /* A small ring keeps the newest; seq shows what was dropped. */
    lt_servo_options_init(&opts);
    opts.log_size = 3;
    assert_int_equal(lt_servo_open("dry-run", &opts, &servo), 0);
    for (int i = 0; i < 10; i++)
        assert_int_equal(lt_servo_set_target(servo, 0, 1000 + i), 0);
    assert_int_equal(lt_servo_log_read(servo, rec, 8), 3);
    for (int i = 0; i < 3; i++) {
        assert_int_equal(rec[i].seq, (uint64_t)(7 + i));
        assert_int_equal(rec[i].value, 1007 + i);
    }
    lt_servo_close(servo);

    opts.log_size = 0;
    assert_int_equal(lt_servo_open("dry-run", &opts, &servo), 0);
    assert_int_equal(lt_servo_set_target(servo, 0, 1000), 0);
    assert_int_equal(lt_servo_log_read(servo, rec, 8), 0);
    lt_servo_close(servo);
}

/* ---- Argument checks ------------------------------------------------ */

static void
test_arguments(void **state)
{
    lt_servo_options opts;
    lt_servo_spec spec;
    lt_servo *servo = (lt_servo *)&servo;
    lt_servo_record rec;
    int ch = 0, tgt = 6000;
    static const lt_servo_io half = { NULL, NULL };

    (void)state;
    lt_servo_options_init(&opts);
    assert_int_equal(opts.timeout_ms, 500);
    assert_int_equal(opts.log_size, 256);
    assert_null(opts.io);
    assert_null(opts.usb_context);
    lt_servo_options_init(NULL);

    assert_int_equal(lt_servo_open(NULL, NULL, &servo), LT_ERROR_NULL);
    assert_null(servo);
    assert_string_equal(lt_last_error(), "lt_servo_open: device is NULL");
    assert_int_equal(lt_servo_open("dry-run", NULL, NULL), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_servo_open: out is NULL");
    assert_int_equal(lt_servo_open("nothing", NULL, &servo), LT_ERROR_PARSE);

    opts.timeout_ms = 0;
    assert_int_equal(lt_servo_open("dry-run", &opts, &servo), LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_servo_open: opts->timeout_ms 0 "
                        "is outside 1..60000");
    opts.timeout_ms = 60001;
    assert_int_equal(lt_servo_open("dry-run", &opts, &servo), LT_ERROR_RANGE);
    lt_servo_options_init(&opts);
    opts.log_size = -1;
    assert_int_equal(lt_servo_open("dry-run", &opts, &servo), LT_ERROR_RANGE);
    opts.log_size = 65537;
    assert_int_equal(lt_servo_open("dry-run", &opts, &servo), LT_ERROR_RANGE);
    lt_servo_options_init(&opts);
    opts.io = &half;
    assert_int_equal(lt_servo_open("dry-run", &opts, &servo), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_servo_open: opts->io lacks "
                        "open_restricted");

    assert_int_equal(lt_servo_open_spec(NULL, NULL, &servo), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_servo_open_spec: spec is NULL");
    assert_int_equal(lt_servo_parse("ssc32:/dev/x", &spec), 0);
    assert_int_equal(lt_servo_open_spec(&spec, NULL, NULL), LT_ERROR_NULL);
    spec.baud = 1234;
    assert_int_equal(lt_servo_open_spec(&spec, NULL, &servo), LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_servo_open_spec: spec->baud "
                        "1234 is not a supported rate");
    spec.baud = 9600;
    spec.path[0] = 'x';
    assert_int_equal(lt_servo_open_spec(&spec, NULL, &servo), LT_ERROR_RANGE);
    spec.kind = (lt_servo_kind)7;
    assert_int_equal(lt_servo_open_spec(&spec, NULL, &servo), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_parse("dry-run", &spec), 0);
    memset(spec.path, 'a', sizeof spec.path);
    assert_int_equal(lt_servo_open_spec(&spec, NULL, &servo), LT_ERROR_RANGE);
    assert_non_null(strstr(lt_last_error(), "not NUL-terminated"));
    assert_int_equal(lt_servo_parse("dry-run", &spec), 0);
    assert_int_equal(lt_servo_open_spec(&spec, NULL, &servo), 0);
    assert_non_null(servo);
    lt_servo_close(servo);

#if !LT_HAVE_LIBUSB
    assert_int_equal(lt_servo_open("usb", NULL, &servo),
                     LT_ERROR_NOT_SUPPORTED);
    assert_non_null(strstr(lt_last_error(), "built without libusb"));
#endif

    /* Every function with a NULL servo. */
    assert_int_equal(lt_servo_reopen(NULL), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_servo_reopen: servo is NULL");
    assert_int_equal(lt_servo_connected(NULL), LT_ERROR_NULL);
    assert_string_equal(lt_servo_name(NULL), "");
    assert_int_equal(lt_servo_kind_of(NULL), LT_ERROR_NULL);
    assert_int_equal(lt_servo_channels(NULL), LT_ERROR_NULL);
    assert_int_equal(lt_servo_target_range(NULL, NULL, NULL), LT_ERROR_NULL);
    assert_int_equal(lt_servo_set_target(NULL, 0, 6000), LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_servo_set_target: servo is NULL");
    assert_int_equal(lt_servo_set_targets(NULL, 1, &ch, &tgt), LT_ERROR_NULL);
    assert_int_equal(lt_servo_set_speed(NULL, 0, 0), LT_ERROR_NULL);
    assert_int_equal(lt_servo_set_accel(NULL, 0, 0), LT_ERROR_NULL);
    assert_int_equal(lt_servo_log_read(NULL, &rec, 1), LT_ERROR_NULL);
    lt_servo_log_clear(NULL);
    lt_servo_close(NULL);

    assert_int_equal(lt_servo_open("dry-run", NULL, &servo), 0);
    assert_int_equal(lt_servo_set_targets(servo, 0, &ch, &tgt),
                     LT_ERROR_RANGE);
    assert_string_equal(lt_last_error(), "lt_servo_set_targets: n 0 is "
                        "outside 1..32");
    assert_int_equal(lt_servo_set_targets(servo, 33, &ch, &tgt),
                     LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_targets(servo, 1, NULL, &tgt),
                     LT_ERROR_NULL);
    assert_string_equal(lt_last_error(), "lt_servo_set_targets: channels is "
                        "NULL");
    assert_int_equal(lt_servo_set_targets(servo, 1, &ch, NULL),
                     LT_ERROR_NULL);
    assert_int_equal(lt_servo_set_speed(servo, -1, 0), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_speed(servo, 0, -1), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_accel(servo, 32, 0), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_accel(servo, 0, -1), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_log_read(servo, &rec, -1), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_log_read(servo, NULL, 1), LT_ERROR_NULL);
    assert_int_equal(lt_servo_log_read(servo, &rec, 1), 0);
    lt_servo_close(servo);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_maestro_encode),
        cmocka_unit_test(test_maestro_usb_encode),
        cmocka_unit_test(test_ssc32_encode),
        cmocka_unit_test(test_parse),
        cmocka_unit_test(test_maestro_serial),
        cmocka_unit_test(test_ssc32_serial),
        cmocka_unit_test(test_serial_lost_and_back),
        cmocka_unit_test(test_serial_timeout),
        cmocka_unit_test(test_serial_open_errors),
        cmocka_unit_test(test_io_functions),
        cmocka_unit_test(test_dry_run),
        cmocka_unit_test(test_arguments),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}

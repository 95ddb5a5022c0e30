/* libFuzzer target: the servo protocol encoders and the device-string
 * parser.  Each encoder must either refuse (negative, buffer untouched)
 * or write a command whose fields decode back to an in-range channel and
 * value; an SSC-32 line must hold only pulses of 500..2500 us. */
#include <libtrack/libtrack.h>
#include <libtrack/lt-servo.h>

#include "fuzz-common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_compact(fz_reader *r)
{
    static const uint8_t ops[3] = {0x84, 0x87, 0x89};
    static const int max[3] = {LT_SERVO_TARGET_MAX, LT_SERVO_SPEED_MAX,
                               LT_SERVO_ACCEL_MAX};
    uint8_t buf[8], before[8];
    int which = fz_range(r, 0, 2);
    size_t size = (size_t)fz_range(r, 0, 8);
    int channel = fz_int(r, -1, LT_MAESTRO_CHANNELS);
    int value = fz_int(r, -1, max[which] + 1);
    int ok = channel >= 0 && channel < LT_MAESTRO_CHANNELS && value >= 0 &&
             value <= max[which] && size >= LT_MAESTRO_COMMAND_SIZE;
    int rc;
    uint8_t *p = fz_u8(r) == 0 ? NULL : buf;

    memset(buf, 0xa5, sizeof buf);
    memcpy(before, buf, sizeof buf);
    rc = which == 0   ? lt_maestro_encode_target(p, size, channel, value)
         : which == 1 ? lt_maestro_encode_speed(p, size, channel, value)
                      : lt_maestro_encode_accel(p, size, channel, value);
    if (!p)
        ok = 0;
    if (rc < 0) {
        FZ_CHECK(!ok, "op %d refused ch %d value %d size %zu: %d", which,
                 channel, value, size, rc);
        FZ_CHECK(memcmp(buf, before, sizeof buf) == 0, "buf touched on error");
        return;
    }
    FZ_CHECK(ok, "op %d accepted ch %d value %d size %zu", which, channel,
             value, size);
    FZ_CHECK(rc == LT_MAESTRO_COMMAND_SIZE, "rc %d", rc);
    FZ_CHECK(buf[0] == ops[which] && buf[1] == channel && buf[2] < 0x80 &&
                 buf[3] < 0x80 && (buf[2] | buf[3] << 7) == value,
             "op %d ch %d value %d: %02x %02x %02x %02x", which, channel,
             value, buf[0], buf[1], buf[2], buf[3]);
    FZ_CHECK(buf[4] == 0xa5, "wrote past the command");
}

static void check_usb(fz_reader *r)
{
    static const int max[3] = {LT_SERVO_TARGET_MAX, LT_SERVO_SPEED_MAX,
                               LT_SERVO_ACCEL_MAX};
    lt_usb_control c, before;
    int which = fz_range(r, 0, 2);
    int channel = fz_int(r, -1, LT_MAESTRO_CHANNELS);
    int value = fz_int(r, -1, max[which] + 1);
    int ok = channel >= 0 && channel < LT_MAESTRO_CHANNELS && value >= 0 &&
             value <= max[which];
    int rc;

    memset(&c, 0x5a, sizeof c);
    before = c;
    rc = which == 0   ? lt_maestro_usb_target(&c, channel, value)
         : which == 1 ? lt_maestro_usb_speed(&c, channel, value)
                      : lt_maestro_usb_accel(&c, channel, value);
    (void)before;
    if (rc < 0) {
        FZ_CHECK(!ok, "usb op %d refused ch %d value %d", which, channel,
                 value);
        return;
    }
    FZ_CHECK(ok && rc == 0, "usb op %d accepted ch %d value %d: %d", which,
             channel, value, rc);
    FZ_CHECK(c.request_type == LT_MAESTRO_USB_REQUEST_TYPE && c.length == 0 &&
                 c.value == value,
             "usb op %d: type %x value %u", which, c.request_type, c.value);
    FZ_CHECK(c.request == (which == 0 ? LT_MAESTRO_REQUEST_SET_TARGET
                                      : LT_MAESTRO_REQUEST_SET_SERVO_VARIABLE),
             "usb op %d: request %x", which, c.request);
    FZ_CHECK(c.index == (which == 2 ? (channel | LT_MAESTRO_USB_ACCEL_FLAG)
                                    : channel),
             "usb op %d: index %x", which, c.index);
    FZ_CHECK(lt_maestro_usb_target(NULL, 0, 0) == LT_ERROR_NULL, "NULL out");
}

static void check_ssc32(fz_reader *r)
{
    int channels[LT_SSC32_CHANNELS + 1], pulses[LT_SSC32_CHANNELS + 1];
    int speeds[LT_SSC32_CHANNELS + 1];
    char buf[LT_SSC32_MOVE_SIZE * (LT_SSC32_CHANNELS + 1) + 8];
    int n = fz_int(r, 1, LT_SSC32_CHANNELS);
    int cap = n >= 1 && n <= LT_SSC32_CHANNELS + 1 ? n : 1;
    size_t size = fz_u8(r) & 1 ? (size_t)fz_range(r, 0, (int)sizeof buf)
                               : sizeof buf;
    int use_speeds = fz_u8(r) & 1, i, rc, ok, len;
    const char *p;

    ok = n >= 1 && n <= LT_SSC32_CHANNELS;
    for (i = 0; i < cap; i++) {
        channels[i] = fz_int(r, 0, LT_SSC32_CHANNELS - 1);
        pulses[i] = fz_int(r, LT_SSC32_PULSE_MIN_US - 1,
                           LT_SSC32_PULSE_MAX_US + 1);
        speeds[i] = fz_int(r, 0, 600);
        ok = ok && channels[i] >= 0 && channels[i] < LT_SSC32_CHANNELS &&
             pulses[i] >= LT_SSC32_PULSE_MIN_US &&
             pulses[i] <= LT_SSC32_PULSE_MAX_US &&
             (!use_speeds ||
              (speeds[i] >= 0 && speeds[i] <= LT_SSC32_SPEED_MAX));
    }
    memset(buf, 'Z', sizeof buf);
    rc = lt_ssc32_encode_move(buf, size, n, channels, pulses,
                              use_speeds ? speeds : NULL);
    if (rc < 0) {
        FZ_CHECK(!ok || rc == LT_ERROR_SIZE, "refused a valid move: %d (%s)",
                 rc, lt_last_error());
        FZ_CHECK(rc != LT_ERROR_SIZE || size == 0 || buf[0] == '\0',
                 "buf not emptied on LT_ERROR_SIZE");
        FZ_CHECK(!ok || size < LT_SSC32_MOVE_SIZE * (size_t)n,
                 "size %zu for %d servos refused", size, n);
        return;
    }
    FZ_CHECK(ok, "accepted an invalid move of %d servos", n);
    len = (int)strlen(buf);
    FZ_CHECK(len == rc && (size_t)rc < size && buf[rc - 1] == '\r',
             "line length %d, rc %d, size %zu", len, rc, size);
    /* Decode the line back and compare. */
    p = buf;
    for (i = 0; i < n; i++) {
        char *end;
        long ch, us, spd = 0;

        FZ_CHECK(*p == '#', "servo %d: '%c'", i, *p);
        ch = strtol(p + 1, &end, 10);
        FZ_CHECK(*end == 'P', "servo %d: no P", i);
        us = strtol(end + 1, &end, 10);
        if (*end == 'S')
            spd = strtol(end + 1, &end, 10);
        p = end;
        FZ_CHECK(ch == channels[i] && us == pulses[i] &&
                     us >= LT_SSC32_PULSE_MIN_US && us <= LT_SSC32_PULSE_MAX_US,
                 "servo %d: #%ldP%ld, asked %d %d", i, ch, us, channels[i],
                 pulses[i]);
        FZ_CHECK(spd == (use_speeds && speeds[i] > 0 ? speeds[i] : 0),
                 "servo %d: speed %ld", i, spd);
    }
    FZ_CHECK(p[0] == '\r' && p[1] == '\0', "line tail");
}

static void check_parse(fz_reader *r)
{
    static const int bauds[] = {1200, 2400, 4800, 9600, 19200, 38400, 57600,
                                115200, 230400};
    lt_servo_spec spec, zero;
    char *s = malloc(r->left + 1);
    size_t i;
    int rc, ok = 0;

    if (!s)
        return;
    memcpy(s, r->p, r->left);
    s[r->left] = '\0';
    memset(&spec, 0x77, sizeof spec);
    memset(&zero, 0, sizeof zero);
    rc = lt_servo_parse(s, &spec);
    if (rc < 0) {
        FZ_CHECK(rc == LT_ERROR_PARSE, "parse rc %d", rc);
        FZ_CHECK(memcmp(&spec, &zero, sizeof spec) == 0, "spec not zeroed");
        FZ_CHECK(*lt_last_error() != '\0', "no message");
    } else {
        FZ_CHECK(rc == 0, "parse rc %d", rc);
        FZ_CHECK(memchr(spec.path, '\0', sizeof spec.path) &&
                     memchr(spec.usb_serial, '\0', sizeof spec.usb_serial),
                 "unterminated spec strings");
        switch (spec.kind) {
        case LT_SERVO_DRY_RUN:
        case LT_SERVO_MAESTRO_USB:
            FZ_CHECK(spec.path[0] == '\0' && spec.baud == 0, "usb/dry path");
            break;
        case LT_SERVO_MAESTRO_SERIAL:
        case LT_SERVO_SSC32:
            FZ_CHECK(spec.path[0] == '/', "path '%s' not absolute", spec.path);
            for (i = 0; i < sizeof bauds / sizeof bauds[0]; i++)
                ok |= spec.baud == bauds[i];
            FZ_CHECK(ok, "baud %d", spec.baud);
            break;
        default:
            FZ_CHECK(0, "kind %d", (int)spec.kind);
        }
    }
    FZ_CHECK(lt_servo_parse(NULL, &spec) == LT_ERROR_NULL, "NULL device");
    free(s);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_reader r = {data, size};
    int i;

    switch (fz_u8(&r) % 4) {
    case 0:
        for (i = 0; i < 8 && r.left; i++)
            check_compact(&r);
        break;
    case 1:
        for (i = 0; i < 8 && r.left; i++)
            check_usb(&r);
        break;
    case 2:
        check_ssc32(&r);
        break;
    default:
        check_parse(&r);
        break;
    }
    return 0;
}

/* libtrack-servo: the servo layer every backend sits under: device
 * strings, the argument and range checks, connecting, losing and
 * reconnecting, the speeds and accelerations kept for reconnection, and
 * the command log. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "servo-private.h"

#define DEFAULT_TIMEOUT_MS 500
#define DEFAULT_LOG_SIZE 256
#define MAX_TIMEOUT_MS 60000
#define MAX_LOG_SIZE 65536
#define DEFAULT_BAUD 9600

static const char accepted_forms[] =
    "use usb, usb:SERIAL, maestro:/dev/ttyACM0, ssc32:/dev/ttyUSB0 "
    "(a path may end in @BAUD) or dry-run";

static const int baud_rates[] = {
    1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200, 230400,
};

static bool
baud_supported(int baud)
{
    for (size_t i = 0; i < sizeof baud_rates / sizeof baud_rates[0]; i++)
        if (baud_rates[i] == baud)
            return true;
    return false;
}

/* Moves a message recorded by a backend behind "fn: ", copying it first
 * since lt_fail() writes where it reads. */
static int
fail_in(const char *fn, int code)
{
    char msg[256];

    snprintf(msg, sizeof msg, "%s", lt_last_error());
    return lt_fail(code, "%s: %s", fn, msg);
}

/* ---- Device strings ----------------------------------------------- */

static int
parse_path(const char *device, const char *rest, lt_servo_spec *spec)
{
    const char *at = strrchr(rest, '@');
    size_t len = at ? (size_t)(at - rest) : strlen(rest);

    if (at) {
        const char *d = at + 1;
        long baud = 0;

        if (*d == '\0')
            return lt_fail(LT_ERROR_PARSE, "lt_servo_parse: \"%.64s\" ends "
                           "in '@' with no baud rate", device);
        for (; *d; d++) {
            if (*d < '0' || *d > '9' || baud > 10000000)
                return lt_fail(LT_ERROR_PARSE, "lt_servo_parse: baud rate "
                               "\"%.16s\" in \"%.64s\" is not a number",
                               at + 1, device);
            baud = baud * 10 + (*d - '0');
        }
        if (!baud_supported((int)baud))
            return lt_fail(LT_ERROR_PARSE, "lt_servo_parse: baud rate %ld "
                           "is not one of 1200, 2400, 4800, 9600, 19200, "
                           "38400, 57600, 115200, 230400", baud);
        spec->baud = (int)baud;
    } else {
        spec->baud = DEFAULT_BAUD;
    }
    if (len == 0)
        return lt_fail(LT_ERROR_PARSE, "lt_servo_parse: \"%.64s\" names no "
                       "serial port; %s", device, accepted_forms);
    if (rest[0] != '/')
        return lt_fail(LT_ERROR_PARSE, "lt_servo_parse: serial port "
                       "\"%.64s\" is not an absolute path (/dev/...)", rest);
    if (len >= sizeof spec->path)
        return lt_fail(LT_ERROR_PARSE, "lt_servo_parse: serial port path is "
                       "%zu bytes, longer than %d", len,
                       LT_SERVO_PATH_MAX - 1);
    for (size_t i = 0; i < len; i++)
        if ((unsigned char)rest[i] < 0x20 || rest[i] == 0x7f)
            return lt_fail(LT_ERROR_PARSE, "lt_servo_parse: serial port "
                           "path has a control character at byte %zu", i);
    memcpy(spec->path, rest, len);
    spec->path[len] = '\0';
    return LT_OK;
}

static int
parse(const char *device, lt_servo_spec *spec)
{
    if (strcmp(device, "dry-run") == 0) {
        spec->kind = LT_SERVO_DRY_RUN;
        return LT_OK;
    }
    if (strcmp(device, "usb") == 0) {
        spec->kind = LT_SERVO_MAESTRO_USB;
        return LT_OK;
    }
    if (strncmp(device, "usb:", 4) == 0) {
        const char *serial = device + 4;
        size_t len = strlen(serial);

        spec->kind = LT_SERVO_MAESTRO_USB;
        if (len == 0)
            return lt_fail(LT_ERROR_PARSE, "lt_servo_parse: \"usb:\" needs a "
                           "serial number after the colon, or use \"usb\" "
                           "for the first Maestro");
        if (len >= sizeof spec->usb_serial)
            return lt_fail(LT_ERROR_PARSE, "lt_servo_parse: USB serial "
                           "number is %zu characters, longer than %d", len,
                           LT_SERVO_USB_SERIAL_MAX - 1);
        /* What libusb_get_string_descriptor_ascii() can give back:
         * printable ASCII.  A space is most likely a typing error. */
        for (size_t i = 0; i < len; i++)
            if (serial[i] <= 0x20 || serial[i] >= 0x7f)
                return lt_fail(LT_ERROR_PARSE, "lt_servo_parse: USB serial "
                               "number \"%.64s\" has a space or non-ASCII "
                               "character at %zu", serial, i);
        memcpy(spec->usb_serial, serial, len + 1);
        return LT_OK;
    }
    if (strncmp(device, "maestro:", 8) == 0) {
        spec->kind = LT_SERVO_MAESTRO_SERIAL;
        return parse_path(device, device + 8, spec);
    }
    if (strncmp(device, "ssc32:", 6) == 0) {
        spec->kind = LT_SERVO_SSC32;
        return parse_path(device, device + 6, spec);
    }
    return lt_fail(LT_ERROR_PARSE, "lt_servo_parse: unknown device "
                   "\"%.64s\"; %s", device, accepted_forms);
}

int
lt_servo_parse(const char *device, lt_servo_spec *spec)
{
    int ret;

    if (!spec)
        return lt_fail(LT_ERROR_NULL, "%s: spec is NULL", __func__);
    memset(spec, 0, sizeof *spec);
    if (!device)
        return lt_fail(LT_ERROR_NULL, "%s: device is NULL", __func__);
    ret = parse(device, spec);
    if (ret < 0)
        memset(spec, 0, sizeof *spec);
    return ret;
}

/* A spec from a caller may not have come from lt_servo_parse(). */
static int
check_spec(const char *fn, const lt_servo_spec *spec)
{
    bool serial = spec->kind == LT_SERVO_MAESTRO_SERIAL ||
                  spec->kind == LT_SERVO_SSC32;

    if (spec->kind < LT_SERVO_DRY_RUN || spec->kind > LT_SERVO_SSC32)
        return lt_fail(LT_ERROR_RANGE, "%s: spec->kind %d is not an "
                       "lt_servo_kind", fn, (int)spec->kind);
    if (!memchr(spec->path, '\0', sizeof spec->path) ||
        !memchr(spec->usb_serial, '\0', sizeof spec->usb_serial))
        return lt_fail(LT_ERROR_RANGE, "%s: spec->path or spec->usb_serial "
                       "is not NUL-terminated", fn);
    if (serial && spec->path[0] != '/')
        return lt_fail(LT_ERROR_RANGE, "%s: spec->path \"%.64s\" is not an "
                       "absolute path", fn, spec->path);
    if (serial && !baud_supported(spec->baud))
        return lt_fail(LT_ERROR_RANGE, "%s: spec->baud %d is not a "
                       "supported rate", fn, spec->baud);
    return LT_OK;
}

/* ---- The log ------------------------------------------------------ */

static void
log_add(lt_servo *servo, lt_servo_op op, int channel, int value, int result)
{
    lt_servo_record *r;

    if (servo->log_size > 0) {
        if (servo->log_len < servo->log_size) {
            r = &servo->log[(servo->log_start + servo->log_len) %
                            servo->log_size];
            servo->log_len++;
        } else {
            r = &servo->log[servo->log_start];
            servo->log_start = (servo->log_start + 1) % servo->log_size;
        }
        r->seq = servo->log_seq;
        r->op = op;
        r->channel = channel;
        r->value = value;
        r->result = result;
    }
    servo->log_seq++;
}

int
lt_servo_log_read(const lt_servo *servo, lt_servo_record *out, int max)
{
    int n;

    if (!servo)
        return lt_fail(LT_ERROR_NULL, "%s: servo is NULL", __func__);
    if (max < 0)
        return lt_fail(LT_ERROR_RANGE, "%s: max %d is negative", __func__,
                       max);
    if (max > 0 && !out)
        return lt_fail(LT_ERROR_NULL, "%s: out is NULL", __func__);
    n = servo->log_len < max ? servo->log_len : max;
    for (int i = 0; i < n; i++)
        out[i] = servo->log[(servo->log_start + i) % servo->log_size];
    return n;
}

void
lt_servo_log_clear(lt_servo *servo)
{
    if (!servo)
        return;
    servo->log_start = 0;
    servo->log_len = 0;
}

/* ---- Connecting --------------------------------------------------- */

void
lt_servo_options_init(lt_servo_options *opts)
{
    if (!opts)
        return;
    memset(opts, 0, sizeof *opts);
    opts->timeout_ms = DEFAULT_TIMEOUT_MS;
    opts->log_size = DEFAULT_LOG_SIZE;
}

static const lt_servo_backend *
backend_for(lt_servo_kind kind)
{
    switch (kind) {
    case LT_SERVO_DRY_RUN: return &lt_servo_dry_run_backend;
    case LT_SERVO_MAESTRO_SERIAL: return &lt_servo_maestro_serial_backend;
    case LT_SERVO_SSC32: return &lt_servo_ssc32_backend;
    case LT_SERVO_MAESTRO_USB:
#if LT_HAVE_LIBUSB
        return &lt_servo_maestro_usb_backend;
#else
        return NULL;
#endif
    default: return NULL;
    }
}

/* The device is gone: let the backend drop what it holds, so that nothing
 * is left pointing at a vanished node, and wait for lt_servo_reopen(). */
static void
disconnect(lt_servo *servo)
{
    if (servo->connected)
        servo->backend->close(servo);
    servo->connected = false;
}

static int
lost(const char *fn, const lt_servo *servo)
{
    return lt_fail(LT_ERROR_NO_DEVICE, "%s: %s was disconnected; "
                   "lt_servo_reopen() connects again", fn, servo->label);
}

/* Sends the speeds and accelerations set so far (a controller that lost
 * power forgot them). */
static int
replay_settings(lt_servo *servo)
{
    const lt_servo_backend *b = servo->backend;

    for (int ch = 0; ch < servo->channels && ch < LT_SERVO_CHANNELS_MAX;
         ch++) {
        int ret;

        if (((servo->speed_set >> ch) & 1u) && b->set_speed) {
            ret = b->set_speed(servo, ch, servo->speed[ch]);
            log_add(servo, LT_SERVO_OP_SPEED, ch, servo->speed[ch], ret);
            if (ret < 0)
                return ret;
        }
        if (((servo->accel_set >> ch) & 1u) && b->set_accel) {
            ret = b->set_accel(servo, ch, servo->accel[ch]);
            log_add(servo, LT_SERVO_OP_ACCEL, ch, servo->accel[ch], ret);
            if (ret < 0)
                return ret;
        }
    }
    return LT_OK;
}

static int
connect_servo(const char *fn, lt_servo *servo)
{
    int ret = servo->backend->open(servo);

    if (ret < 0)
        return fail_in(fn, ret);
    servo->connected = true;
    ret = replay_settings(servo);
    if (ret < 0) {
        /* Half set up is not connected: the caller tries again later. */
        disconnect(servo);
        return fail_in(fn, ret);
    }
    return LT_OK;
}

/* fn names the public function in messages. */
static int
open_spec(const char *fn, const lt_servo_spec *spec,
          const lt_servo_options *opts, lt_servo **out)
{
    lt_servo_options o;
    lt_servo *servo;
    int ret;

    if ((ret = check_spec(fn, spec)) < 0)
        return ret;
    if (opts) {
        o = *opts;
    } else {
        lt_servo_options_init(&o);
    }
    if (o.io && (!o.io->open_restricted || !o.io->close_restricted))
        return lt_fail(LT_ERROR_NULL, "%s: opts->io lacks %s", fn,
                       !o.io->open_restricted ? "open_restricted"
                                              : "close_restricted");
    if (o.timeout_ms < 1 || o.timeout_ms > MAX_TIMEOUT_MS)
        return lt_fail(LT_ERROR_RANGE, "%s: opts->timeout_ms %d is outside "
                       "1..%d", fn, o.timeout_ms, MAX_TIMEOUT_MS);
    if (o.log_size < 0 || o.log_size > MAX_LOG_SIZE)
        return lt_fail(LT_ERROR_RANGE, "%s: opts->log_size %d is outside "
                       "0..%d", fn, o.log_size, MAX_LOG_SIZE);
    if (!backend_for(spec->kind))
        return lt_fail(LT_ERROR_NOT_SUPPORTED, "%s: this libtrack-servo was "
                       "built without libusb, so \"usb\" is not available; "
                       "use maestro:/dev/ttyACM0 (the Maestro's command "
                       "port)", fn);

    servo = calloc(1, sizeof *servo);
    if (!servo)
        return lt_fail(LT_ERROR_NO_MEMORY, "%s: no memory", fn);
    servo->spec = *spec;
    servo->opts = o;
    servo->backend = backend_for(spec->kind);
    servo->fd = -1;
    servo->log_size = o.log_size;
    if (o.log_size > 0) {
        servo->log = calloc((size_t)o.log_size, sizeof *servo->log);
        if (!servo->log) {
            free(servo);
            return lt_fail(LT_ERROR_NO_MEMORY, "%s: no memory for a log of "
                           "%d records", fn, o.log_size);
        }
    }
    ret = connect_servo(fn, servo);
    if (ret < 0) {
        lt_servo_close(servo);
        return ret;
    }
    *out = servo;
    return LT_OK;
}

int
lt_servo_open_spec(const lt_servo_spec *spec, const lt_servo_options *opts,
                   lt_servo **out)
{
    if (!out)
        return lt_fail(LT_ERROR_NULL, "%s: out is NULL", __func__);
    *out = NULL;
    if (!spec)
        return lt_fail(LT_ERROR_NULL, "%s: spec is NULL", __func__);
    return open_spec(__func__, spec, opts, out);
}

int
lt_servo_open(const char *device, const lt_servo_options *opts,
              lt_servo **out)
{
    lt_servo_spec spec;
    int ret;

    if (!out)
        return lt_fail(LT_ERROR_NULL, "%s: out is NULL", __func__);
    *out = NULL;
    if (!device)
        return lt_fail(LT_ERROR_NULL, "%s: device is NULL", __func__);
    ret = lt_servo_parse(device, &spec);
    if (ret < 0)
        return ret;
    return open_spec(__func__, &spec, opts, out);
}

void
lt_servo_close(lt_servo *servo)
{
    if (!servo)
        return;
    disconnect(servo);
    free(servo->log);
    free(servo);
}

int
lt_servo_reopen(lt_servo *servo)
{
    if (!servo)
        return lt_fail(LT_ERROR_NULL, "%s: servo is NULL", __func__);
    disconnect(servo);
    return connect_servo(__func__, servo);
}

int
lt_servo_connected(const lt_servo *servo)
{
    if (!servo)
        return lt_fail(LT_ERROR_NULL, "%s: servo is NULL", __func__);
    return servo->connected ? 1 : 0;
}

const char *
lt_servo_name(const lt_servo *servo)
{
    return servo ? servo->label : "";
}

int
lt_servo_kind_of(const lt_servo *servo)
{
    if (!servo)
        return lt_fail(LT_ERROR_NULL, "%s: servo is NULL", __func__);
    return (int)servo->spec.kind;
}

int
lt_servo_channels(const lt_servo *servo)
{
    if (!servo)
        return lt_fail(LT_ERROR_NULL, "%s: servo is NULL", __func__);
    return servo->channels;
}

int
lt_servo_target_range(const lt_servo *servo, int *min, int *max)
{
    if (!servo)
        return lt_fail(LT_ERROR_NULL, "%s: servo is NULL", __func__);
    if (min)
        *min = servo->backend->min_target;
    if (max)
        *max = servo->backend->max_target;
    return LT_OK;
}

/* ---- Commands ----------------------------------------------------- */

static int
check_channel(const char *fn, const lt_servo *servo, const char *what,
              int channel)
{
    if (channel < 0 || channel >= servo->channels)
        return lt_fail(LT_ERROR_RANGE, "%s: %s %d is outside 0..%d (%s)", fn,
                       what, channel, servo->channels - 1, servo->label);
    return LT_OK;
}

/* After a backend call: a device that went away is disconnected, so that
 * the next command fails fast and lt_servo_reopen() starts clean. */
static int
settle(const char *fn, lt_servo *servo, int ret)
{
    if (ret == LT_ERROR_NO_DEVICE)
        disconnect(servo);
    return ret < 0 ? fail_in(fn, ret) : ret;
}

static int
set_targets(const char *fn, lt_servo *servo, int n, const int *channels,
            const int *targets)
{
    const lt_servo_backend *b = servo->backend;
    int ret;

    for (int i = 0; i < n; i++) {
        char what[24];

        snprintf(what, sizeof what, n == 1 ? "channel" : "channels[%d]", i);
        if ((ret = check_channel(fn, servo, what, channels[i])) < 0)
            return ret;
        if (targets[i] < b->min_target || targets[i] > b->max_target)
            return lt_fail(LT_ERROR_RANGE, "%s: target %d of channel %d is "
                           "outside %d..%d quarter-microseconds (%s); not "
                           "sent", fn, targets[i], channels[i],
                           b->min_target, b->max_target, servo->label);
    }
    ret = servo->connected ? b->set_targets(servo, n, channels, targets)
                           : lost(fn, servo);
    for (int i = 0; i < n; i++)
        log_add(servo, LT_SERVO_OP_TARGET, channels[i], targets[i], ret);
    if (!servo->connected)
        return ret;
    return settle(fn, servo, ret);
}

int
lt_servo_set_target(lt_servo *servo, int channel, int target)
{
    if (!servo)
        return lt_fail(LT_ERROR_NULL, "%s: servo is NULL", __func__);
    return set_targets(__func__, servo, 1, &channel, &target);
}

int
lt_servo_set_targets(lt_servo *servo, int n, const int *channels,
                     const int *targets)
{
    if (!servo)
        return lt_fail(LT_ERROR_NULL, "%s: servo is NULL", __func__);
    if (n < 1 || n > LT_SERVO_CHANNELS_MAX)
        return lt_fail(LT_ERROR_RANGE, "%s: n %d is outside 1..%d", __func__,
                       n, LT_SERVO_CHANNELS_MAX);
    if (!channels || !targets)
        return lt_fail(LT_ERROR_NULL, "%s: %s is NULL", __func__,
                       !channels ? "channels" : "targets");
    return set_targets(__func__, servo, n, channels, targets);
}

/* A speed or an acceleration, checked by the caller: kept first, so that
 * a reconnection applies it even if this send fails, then sent. */
static int
set_variable(const char *fn, lt_servo *servo, lt_servo_op op, int channel,
             int value)
{
    const lt_servo_backend *b = servo->backend;
    bool speed = op == LT_SERVO_OP_SPEED;
    int (*send)(lt_servo *, int, int) = speed ? b->set_speed : b->set_accel;
    int ret;

    if (speed) {
        servo->speed[channel] = value;
        servo->speed_set |= 1u << channel;
    } else {
        servo->accel[channel] = value;
        servo->accel_set |= 1u << channel;
    }
    if (!servo->connected)
        ret = lost(fn, servo);
    else
        ret = send ? send(servo, channel, value) : LT_OK;
    log_add(servo, op, channel, value, ret);
    if (!servo->connected)
        return ret;
    return settle(fn, servo, ret);
}

int
lt_servo_set_speed(lt_servo *servo, int channel, int speed)
{
    const lt_servo_backend *b;
    int ret;

    if (!servo)
        return lt_fail(LT_ERROR_NULL, "%s: servo is NULL", __func__);
    b = servo->backend;
    if ((ret = check_channel(__func__, servo, "channel", channel)) < 0)
        return ret;
    if (speed < 0 || speed > b->max_speed)
        return lt_fail(LT_ERROR_RANGE, "%s: speed %d is outside 0..%d (%s)%s",
                       __func__, speed, b->max_speed, servo->label,
                       b->max_speed < LT_SERVO_SPEED_MAX
                           ? ": 25 us/s a unit, at most 65535 us/s" : "");
    return set_variable(__func__, servo, LT_SERVO_OP_SPEED, channel, speed);
}

int
lt_servo_set_accel(lt_servo *servo, int channel, int accel)
{
    int ret;

    if (!servo)
        return lt_fail(LT_ERROR_NULL, "%s: servo is NULL", __func__);
    if ((ret = check_channel(__func__, servo, "channel", channel)) < 0)
        return ret;
    if (accel < 0 || accel > LT_SERVO_ACCEL_MAX)
        return lt_fail(LT_ERROR_RANGE, "%s: acceleration %d is outside "
                       "0..%d", __func__, accel, LT_SERVO_ACCEL_MAX);
    if (!servo->backend->has_accel && accel != 0)
        return lt_fail(LT_ERROR_NOT_SUPPORTED, "%s: the %s has no "
                       "acceleration limit; only 0 is accepted", __func__,
                       servo->label);
    return set_variable(__func__, servo, LT_SERVO_OP_ACCEL, channel, accel);
}

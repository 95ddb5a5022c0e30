/* libtrack-servo: the Pololu Maestro's two command encodings, pure functions
 * shared by the serial and USB backends and usable by fuzzers: the
 * compact serial protocol and the native-USB control requests (see
 * docs/servo.md for the sources). */
#include "servo-private.h"

/* Compact command bytes (User's Guide 5.e). */
#define MAESTRO_CMD_SET_TARGET 0x84
#define MAESTRO_CMD_SET_SPEED 0x87
#define MAESTRO_CMD_SET_ACCEL 0x89

static int
check_channel(const char *fn, int channel)
{
    if (channel < 0 || channel >= LT_MAESTRO_CHANNELS)
        return lt_fail(LT_ERROR_RANGE, "%s: channel %d is outside 0..%d",
                       fn, channel, LT_MAESTRO_CHANNELS - 1);
    return LT_OK;
}

static int
check_value(const char *fn, const char *what, int value, int max)
{
    if (value < 0 || value > max)
        return lt_fail(LT_ERROR_RANGE, "%s: %s %d is outside 0..%d", fn,
                       what, value, max);
    return LT_OK;
}

/* A command byte, the channel, then the value split into two data bytes of
 * 7 bits each (data bytes keep their top bit clear, which is how the
 * Maestro tells them from command bytes). */
static int
encode(const char *fn, uint8_t *buf, size_t size, uint8_t cmd, int channel,
       const char *what, int value, int max)
{
    int ret;

    if (!buf)
        return lt_fail(LT_ERROR_NULL, "%s: buf is NULL", fn);
    if (size < LT_MAESTRO_COMMAND_SIZE)
        return lt_fail(LT_ERROR_SIZE, "%s: size %zu is less than the %d "
                       "bytes of a command", fn, size,
                       LT_MAESTRO_COMMAND_SIZE);
    if ((ret = check_channel(fn, channel)) < 0 ||
        (ret = check_value(fn, what, value, max)) < 0)
        return ret;
    buf[0] = cmd;
    buf[1] = (uint8_t)channel;
    buf[2] = (uint8_t)(value & 0x7f);
    buf[3] = (uint8_t)((value >> 7) & 0x7f);
    return LT_MAESTRO_COMMAND_SIZE;
}

int
lt_maestro_encode_target(uint8_t *buf, size_t size, int channel, int target)
{
    return encode(__func__, buf, size, MAESTRO_CMD_SET_TARGET, channel,
                  "target", target, LT_SERVO_TARGET_MAX);
}

int
lt_maestro_encode_speed(uint8_t *buf, size_t size, int channel, int speed)
{
    return encode(__func__, buf, size, MAESTRO_CMD_SET_SPEED, channel,
                  "speed", speed, LT_SERVO_SPEED_MAX);
}

int
lt_maestro_encode_accel(uint8_t *buf, size_t size, int channel, int accel)
{
    return encode(__func__, buf, size, MAESTRO_CMD_SET_ACCEL, channel,
                  "acceleration", accel, LT_SERVO_ACCEL_MAX);
}

/* The USB requests take the same ranges as the serial commands, though
 * wValue could carry 16 bits: one range for both ways of talking to the
 * same controller, so that a value never works over one and not the
 * other. */
static int
usb_request(const char *fn, lt_usb_control *out, uint8_t request,
            int channel, int index_flag, const char *what, int value,
            int max)
{
    int ret;

    if (!out)
        return lt_fail(LT_ERROR_NULL, "%s: out is NULL", fn);
    if ((ret = check_channel(fn, channel)) < 0 ||
        (ret = check_value(fn, what, value, max)) < 0)
        return ret;
    out->request_type = LT_MAESTRO_USB_REQUEST_TYPE;
    out->request = request;
    out->value = (uint16_t)value;
    out->index = (uint16_t)(channel | index_flag);
    out->length = 0;
    return LT_OK;
}

int
lt_maestro_usb_target(lt_usb_control *out, int channel, int target)
{
    return usb_request(__func__, out, LT_MAESTRO_REQUEST_SET_TARGET, channel,
                       0, "target", target, LT_SERVO_TARGET_MAX);
}

int
lt_maestro_usb_speed(lt_usb_control *out, int channel, int speed)
{
    return usb_request(__func__, out, LT_MAESTRO_REQUEST_SET_SERVO_VARIABLE,
                       channel, 0, "speed", speed, LT_SERVO_SPEED_MAX);
}

int
lt_maestro_usb_accel(lt_usb_control *out, int channel, int accel)
{
    return usb_request(__func__, out, LT_MAESTRO_REQUEST_SET_SERVO_VARIABLE,
                       channel, LT_MAESTRO_USB_ACCEL_FLAG, "acceleration",
                       accel, LT_SERVO_ACCEL_MAX);
}

/* libtrack-servo: the Pololu Maestro over its native USB interface, through
 * libusb: enumeration by vendor, product and serial number, and vendor
 * control transfers on endpoint 0 (see docs/servo.md for the protocol's
 * sources).
 *
 * No interface is claimed and no kernel driver detached: requests to the
 * device recipient need neither, and the Maestro's two serial ports stay
 * with cdc_acm, where other programs may be using them. */
#include <stdio.h>
#include <string.h>

#include <libusb.h>

#include "servo-private.h"

static const struct {
    uint16_t product;
    int channels;
    const char *name;
} maestro_models[] = {
    { 0x0089, 6, "Pololu Micro Maestro 6" },
    { 0x008a, 12, "Pololu Mini Maestro 12" },
    { 0x008b, 18, "Pololu Mini Maestro 18" },
    { 0x008c, 24, "Pololu Mini Maestro 24" },
};

#define MODEL_COUNT (sizeof maestro_models / sizeof maestro_models[0])
#define WHAT "Pololu Maestro (USB 1ffb:0089/008a/008b/008c)"

static int
model_of(const struct libusb_device_descriptor *d)
{
    if (d->idVendor != LT_MAESTRO_USB_VENDOR)
        return -1;
    for (size_t i = 0; i < MODEL_COUNT; i++)
        if (maestro_models[i].product == d->idProduct)
            return (int)i;
    return -1;
}

static void
drop_context(lt_servo *servo)
{
    if (servo->usb_own_ctx && servo->usb_ctx)
        libusb_exit(servo->usb_ctx);
    servo->usb_ctx = NULL;
    servo->usb_own_ctx = false;
}

static void
maestro_usb_close(lt_servo *servo)
{
    if (servo->usb)
        libusb_close(servo->usb);
    servo->usb = NULL;
    /* Our own context goes too: the next attempt starts from a fresh scan
     * of the bus rather than from what hot-plug events said so far. */
    drop_context(servo);
}

/* Appends ", s" to a list of the serial numbers seen, for the message
 * when none matches. */
static void
note_serial(char *list, size_t size, const char *s)
{
    size_t len = strlen(list);

    if (len + 1 < size)
        snprintf(list + len, size - len, "%s%s", len ? ", " : "", s);
}

static int
maestro_usb_open(lt_servo *servo)
{
    const char *want = servo->spec.usb_serial;
    libusb_device **list = NULL;
    char seen[160] = "";
    char why[160] = "";
    int found = 0, ret;
    ssize_t n;

    if (servo->opts.usb_context) {
        servo->usb_ctx = servo->opts.usb_context;
        servo->usb_own_ctx = false;
    } else {
        ret = libusb_init(&servo->usb_ctx);
        if (ret < 0) {
            servo->usb_ctx = NULL;
            return lt_fail(LT_ERROR_NO_DEVICE, "cannot start libusb to look "
                           "for a " WHAT ": %s", libusb_strerror(ret));
        }
        servo->usb_own_ctx = true;
    }

    n = libusb_get_device_list(servo->usb_ctx, &list);
    if (n < 0) {
        drop_context(servo);
        return lt_fail(LT_ERROR_NO_DEVICE, "cannot list USB devices to look "
                       "for a " WHAT ": %s", libusb_strerror((int)n));
    }

    for (ssize_t i = 0; i < n && !servo->usb; i++) {
        struct libusb_device_descriptor desc;
        libusb_device_handle *h;
        unsigned char serial[LT_SERVO_USB_SERIAL_MAX] = "";
        int model;

        if (libusb_get_device_descriptor(list[i], &desc) < 0 ||
            (model = model_of(&desc)) < 0)
            continue;
        found++;
        ret = libusb_open(list[i], &h);
        if (ret < 0) {
            snprintf(why, sizeof why, "; bus %d device %d: %s%s",
                     libusb_get_bus_number(list[i]),
                     libusb_get_device_address(list[i]),
                     libusb_strerror(ret),
                     ret == LIBUSB_ERROR_ACCESS
                         ? " (a udev rule must give the user access)" : "");
            continue;
        }
        if (desc.iSerialNumber &&
            libusb_get_string_descriptor_ascii(h, desc.iSerialNumber, serial,
                                               sizeof serial) < 0)
            serial[0] = '\0';
        if (want[0] && strcmp((const char *)serial, want) != 0) {
            note_serial(seen, sizeof seen,
                        serial[0] ? (const char *)serial : "(unreadable)");
            libusb_close(h);
            continue;
        }
        servo->usb = h;
        servo->channels = maestro_models[model].channels;
        snprintf(servo->label, sizeof servo->label,
                 "%s (USB %04x:%04x, serial %s)", maestro_models[model].name,
                 desc.idVendor, desc.idProduct,
                 serial[0] ? (const char *)serial : "unknown");
    }
    libusb_free_device_list(list, 1);

    if (servo->usb)
        return LT_OK;
    drop_context(servo);
    if (want[0])
        return lt_fail(LT_ERROR_NO_DEVICE, "no Pololu Maestro with serial "
                       "number %s found (found: %s)%s", want,
                       seen[0] ? seen : "none", why);
    if (found > 0)
        return lt_fail(LT_ERROR_NO_DEVICE, "found %d " WHAT " but could not "
                       "open it%s", found, why);
    return lt_fail(LT_ERROR_NO_DEVICE, "no " WHAT " found");
}

/* A request with no data stage.  A device that has gone says so as
 * LIBUSB_ERROR_NO_DEVICE; a stall (a request the firmware refuses) or a
 * timeout is an I/O error on a device that is still there. */
static int
control(lt_servo *servo, const lt_usb_control *c)
{
    int ret = libusb_control_transfer(servo->usb, c->request_type,
                                      c->request, c->value, c->index, NULL,
                                      0, (unsigned)servo->opts.timeout_ms);

    if (ret >= 0)
        return LT_OK;
    return lt_fail(ret == LIBUSB_ERROR_NO_DEVICE ? LT_ERROR_NO_DEVICE
                                                 : LT_ERROR_IO,
                   "%s: request 0x%02x (value %u, index 0x%02x) failed: %s",
                   servo->label, c->request, c->value, c->index,
                   libusb_strerror(ret));
}

static int
maestro_usb_set_targets(lt_servo *servo, int n, const int *channels,
                        const int *targets)
{
    for (int i = 0; i < n; i++) {
        lt_usb_control c;
        int ret = lt_maestro_usb_target(&c, channels[i], targets[i]);

        if (ret < 0 || (ret = control(servo, &c)) < 0)
            return ret;
    }
    return LT_OK;
}

static int
maestro_usb_set_speed(lt_servo *servo, int channel, int speed)
{
    lt_usb_control c;
    int ret = lt_maestro_usb_speed(&c, channel, speed);

    return ret < 0 ? ret : control(servo, &c);
}

static int
maestro_usb_set_accel(lt_servo *servo, int channel, int accel)
{
    lt_usb_control c;
    int ret = lt_maestro_usb_accel(&c, channel, accel);

    return ret < 0 ? ret : control(servo, &c);
}

const lt_servo_backend lt_servo_maestro_usb_backend = {
    .name = "maestro-usb",
    .max_channels = LT_MAESTRO_CHANNELS,
    .min_target = 0,
    .max_target = LT_SERVO_TARGET_MAX,
    .max_speed = LT_SERVO_SPEED_MAX,
    .has_accel = true,
    .open = maestro_usb_open,
    .close = maestro_usb_close,
    .set_targets = maestro_usb_set_targets,
    .set_speed = maestro_usb_set_speed,
    .set_accel = maestro_usb_set_accel,
};

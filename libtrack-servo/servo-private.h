/* libtrack-servo internals: the table of operations each backend fills,
 * the servo object they share, and the serial-port helpers used by both
 * serial backends.  Not installed. */
#ifndef LIBTRACK_SERVO_PRIVATE_H
#define LIBTRACK_SERVO_PRIVATE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <libtrack/lt-servo.h>

#include "lt-private.h"
#include "lt-servo-config.h"

struct libusb_device_handle;

/* A backend.  The generic layer (servo.c) checks every argument against
 * the servo's channels, min_target..max_target, max_speed and has_accel
 * before it calls set_targets, set_speed or set_accel, and calls them only
 * while connected.  Each returns 0 or a negative lt_error with lt_fail();
 * LT_ERROR_NO_DEVICE means the device is gone, and the generic layer then
 * calls close and marks the servo disconnected. */
typedef struct {
    const char *name;                  /* for messages: "maestro-usb" */
    int max_channels;
    int min_target, max_target;        /* quarter-microseconds */
    int max_speed;                     /* Maestro units */
    bool has_accel;                    /* else only 0 is accepted */
    /* Connects as servo->spec says; sets servo->channels and
     * servo->label.  On failure leaves nothing open. */
    int (*open)(lt_servo *servo);
    void (*close)(lt_servo *servo);
    int (*set_targets)(lt_servo *servo, int n, const int *channels,
                       const int *targets);
    /* NULL: nothing to send (the SSC-32 sends speeds with each move). */
    int (*set_speed)(lt_servo *servo, int channel, int speed);
    int (*set_accel)(lt_servo *servo, int channel, int accel);
} lt_servo_backend;

struct lt_servo {
    lt_servo_spec spec;
    lt_servo_options opts;
    const lt_servo_backend *backend;
    bool connected;
    int channels;
    char label[LT_SERVO_PATH_MAX + 96];

    /* Speeds and accelerations set so far, re-sent on reopen; the SSC-32
     * also sends the speed with each move. */
    int speed[LT_SERVO_CHANNELS_MAX];
    int accel[LT_SERVO_CHANNELS_MAX];
    uint32_t speed_set, accel_set;     /* bit per channel */

    /* Serial backends. */
    int fd;

    /* Maestro USB. */
    struct libusb_context *usb_ctx;
    bool usb_own_ctx;
    struct libusb_device_handle *usb;

    /* The log, a ring of log_size records. */
    lt_servo_record *log;
    int log_size, log_start, log_len;
    uint64_t log_seq;
};

extern const lt_servo_backend lt_servo_dry_run_backend;
extern const lt_servo_backend lt_servo_maestro_serial_backend;
extern const lt_servo_backend lt_servo_ssc32_backend;
#if LT_HAVE_LIBUSB
extern const lt_servo_backend lt_servo_maestro_usb_backend;
#endif

/* Serial ports (serial.c).  Opens servo->spec.path through the servo's io
 * functions and makes it a raw 8N1 terminal at servo->spec.baud with no
 * flow control; sets servo->fd, servo->channels and a label "<name> on
 * <path> at <baud> baud".  what names the device in messages ("Maestro",
 * "SSC-32").  Returns 0 or LT_ERROR_NO_DEVICE / LT_ERROR_IO with a message
 * naming the path and the system's reason. */
int lt_servo_serial_open(lt_servo *servo, const char *what, const char *name,
                         int channels);
void lt_servo_serial_close(lt_servo *servo);
/* Writes all of buf within the servo's timeout.  A vanished port (EIO,
 * ENXIO, ENODEV, a hang-up) is LT_ERROR_NO_DEVICE, a timeout or any other
 * failure LT_ERROR_IO. */
int lt_servo_serial_write(lt_servo *servo, const void *buf, size_t len);

#endif /* LIBTRACK_SERVO_PRIVATE_H */

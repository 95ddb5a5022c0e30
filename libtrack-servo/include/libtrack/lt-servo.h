/* libtrack-servo: servo controllers that point the camera (a library of
 * its own beside libtrack: pkg-config libtrack-servo).
 *
 * One handle, lt_servo, over four backends chosen by a device string:
 * "usb" or "usb:SERIAL" (a Pololu Maestro through libusb, in builds with
 * it), "maestro:PATH[@BAUD]" (a Maestro on a serial port, compact
 * protocol), "ssc32:PATH[@BAUD]" (a Lynxmotion SSC-32 on a serial port)
 * and "dry-run" (sends nothing, logs).  Every argument is checked and
 * nothing out of the controller's range is ever sent (LT_ERROR_RANGE).  A
 * device that goes away makes commands return LT_ERROR_NO_DEVICE until
 * lt_servo_reopen() succeeds.  Not thread-safe; failures record a message
 * for lt_last_error().
 *
 * Units: a target is a pulse width in quarter-microseconds, as
 * lt_pantilt_command's pan_qus and tilt_qus give it (6000 = 1500 us;
 * 0 stops a Maestro's pulses on that channel; the SSC-32 takes 2000..10000
 * and rounds to whole microseconds).  A speed is in 0.25 us per 10 ms (25
 * us per second), an acceleration in 0.25 us per 10 ms per 80 ms; 0 means
 * no limit for both.
 *
 * docs/servo.md is the manual: the device strings in full, the units,
 * the lifetime and reconnection, and the protocols' sources.
 */
#ifndef LIBTRACK_LT_SERVO_H
#define LIBTRACK_LT_SERVO_H

#include <stddef.h>
#include <stdint.h>

#include <libtrack/lt-common.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Ranges, in the units above. */
#define LT_SERVO_TARGET_MAX 16383      /* 14 bits, quarter-microseconds */
#define LT_SERVO_SPEED_MAX 16383       /* 14 bits */
#define LT_SERVO_ACCEL_MAX 255
#define LT_SERVO_CHANNELS_MAX 32       /* the most any backend has */

#define LT_MAESTRO_CHANNELS 24         /* Mini Maestro 24, the largest */
#define LT_MAESTRO_USB_VENDOR 0x1ffb
#define LT_MAESTRO_COMMAND_SIZE 4      /* bytes of one compact command */

#define LT_SSC32_CHANNELS 32
#define LT_SSC32_PULSE_MIN_US 500
#define LT_SSC32_PULSE_MAX_US 2500
#define LT_SSC32_SPEED_MAX 65535       /* us per second in "S<spd>" */
/* The longest line lt_ssc32_encode_move() writes for one servo,
 * "#31P2500S65535\r", plus its NUL. */
#define LT_SSC32_MOVE_SIZE 16

/* ---- Pure encoders: no state, no I/O, every input checked ---------- */

/* The Maestro compact-protocol command that sets channel's target
 * (0x84, channel, target & 0x7f, target >> 7), written to buf.
 * channel 0..LT_MAESTRO_CHANNELS-1, target 0..LT_SERVO_TARGET_MAX.
 * Returns LT_MAESTRO_COMMAND_SIZE, or LT_ERROR_NULL, LT_ERROR_SIZE (size
 * too small), LT_ERROR_RANGE; buf is untouched on error. */
LT_API int lt_maestro_encode_target(uint8_t *buf, size_t size, int channel,
                                    int target);
/* Set Speed, 0x87; speed 0..LT_SERVO_SPEED_MAX. */
LT_API int lt_maestro_encode_speed(uint8_t *buf, size_t size, int channel,
                                   int speed);
/* Set Acceleration, 0x89; accel 0..LT_SERVO_ACCEL_MAX. */
LT_API int lt_maestro_encode_accel(uint8_t *buf, size_t size, int channel,
                                   int accel);

/* The setup packet of a USB control transfer with no data stage. */
typedef struct {
    uint8_t request_type;   /* bmRequestType */
    uint8_t request;        /* bRequest */
    uint16_t value;         /* wValue */
    uint16_t index;         /* wIndex */
    uint16_t length;        /* wLength: always 0 here */
} lt_usb_control;

#define LT_MAESTRO_USB_REQUEST_TYPE 0x40   /* vendor, OUT, to the device */
#define LT_MAESTRO_REQUEST_SET_SERVO_VARIABLE 0x84
#define LT_MAESTRO_REQUEST_SET_TARGET 0x85
#define LT_MAESTRO_USB_ACCEL_FLAG 0x80     /* in wIndex: acceleration */

/* The Maestro's native-USB requests: set target (0x85, wValue = target,
 * wIndex = channel), set speed (0x84, wIndex = channel) and set
 * acceleration (0x84, wIndex = channel | 0x80).  Same ranges as the
 * compact commands.  Return 0, or LT_ERROR_NULL, LT_ERROR_RANGE. */
LT_API int lt_maestro_usb_target(lt_usb_control *out, int channel,
                                 int target);
LT_API int lt_maestro_usb_speed(lt_usb_control *out, int channel,
                                int speed);
LT_API int lt_maestro_usb_accel(lt_usb_control *out, int channel,
                                int accel);

/* One SSC-32 line moving n servos together: "#<ch>P<us>" for each, with
 * "S<spd>" after it when speeds is given and speeds[i] > 0, then "\r";
 * e.g. "#0P1500#1P1750S500\r".  channels[i] 0..31, pulse_us[i] 500..2500,
 * speeds[i] 0..LT_SSC32_SPEED_MAX us per second (speeds may be NULL);
 * 1 <= n <= LT_SSC32_CHANNELS.  Writes a NUL after the line; size
 * LT_SSC32_MOVE_SIZE * n always suffices.  Returns the line's length
 * without the NUL, or LT_ERROR_NULL, LT_ERROR_RANGE, LT_ERROR_SIZE (buf
 * too small; buf then holds ""). */
LT_API int lt_ssc32_encode_move(char *buf, size_t size, int n,
                                const int *channels, const int *pulse_us,
                                const int *speeds);

/* ---- Device strings ----------------------------------------------- */

typedef enum {
    LT_SERVO_DRY_RUN = 0,
    LT_SERVO_MAESTRO_USB = 1,
    LT_SERVO_MAESTRO_SERIAL = 2,
    LT_SERVO_SSC32 = 3
} lt_servo_kind;

#define LT_SERVO_PATH_MAX 256
#define LT_SERVO_USB_SERIAL_MAX 128   /* a USB string holds <= 126 chars */

/* A parsed device string. */
typedef struct {
    lt_servo_kind kind;
    char path[LT_SERVO_PATH_MAX];          /* serial backends, else "" */
    char usb_serial[LT_SERVO_USB_SERIAL_MAX]; /* "usb:SERIAL", else "" */
    int baud;                              /* serial backends, else 0 */
} lt_servo_spec;

/* Parses a device string (the forms at the top of this file, in full in
 * docs/servo.md) into *spec.  Returns 0, or LT_ERROR_NULL, LT_ERROR_PARSE
 * with a message that names the fault and lists the accepted forms;
 * *spec is zeroed on error. */
LT_API int lt_servo_parse(const char *device, lt_servo_spec *spec);

/* ---- Devices ---------------------------------------------------------- */

struct libusb_context;

/* How a serial backend opens and closes its port, in the manner of
 * libinput's open_restricted: a caller may open through a privileged
 * helper, or a test may watch the calls.  open_restricted returns a file
 * descriptor, or a negative errno; flags are open(2) flags.  The servo
 * then configures the terminal itself (termios), writes to it and hands
 * it back to close_restricted. */
typedef struct {
    int (*open_restricted)(const char *path, int flags, void *user_data);
    void (*close_restricted)(int fd, void *user_data);
} lt_servo_io;

typedef struct {
    /* NULL: open(2) and close(2).  The structure must outlive the servo. */
    const lt_servo_io *io;
    void *user_data;                   /* passed to io's functions */
    /* The libusb context to enumerate and talk in; NULL: the servo makes
     * its own, and a new one at each lt_servo_reopen(), so that each
     * attempt sees the bus as it is.  A caller's context must outlive the
     * servo. */
    struct libusb_context *usb_context;
    int timeout_ms;        /* per command, 1..60000; default 500 */
    int log_size;          /* commands kept in the log, 0..65536; 256 */
} lt_servo_options;

/* The defaults: no io, no context, 500 ms, 256 records. */
LT_API void lt_servo_options_init(lt_servo_options *opts);

typedef struct lt_servo lt_servo;

/* Parses device and connects to it.  opts may be NULL (the defaults).
 * Returns 0 and *out, or LT_ERROR_NULL, LT_ERROR_PARSE, LT_ERROR_RANGE
 * (an option), LT_ERROR_NO_MEMORY, LT_ERROR_NOT_SUPPORTED ("usb" in a
 * build without libusb), LT_ERROR_NO_DEVICE (nothing found, or it cannot
 * be opened; the message says what and why: "no Pololu Maestro (USB
 * 1ffb:0089/008a/008b/008c) found", "cannot open /dev/ttyACM0 (Maestro):
 * No such file or directory"), LT_ERROR_IO; *out is NULL on error. */
LT_API int lt_servo_open(const char *device, const lt_servo_options *opts,
                         lt_servo **out);
/* The same from a parsed string. */
LT_API int lt_servo_open_spec(const lt_servo_spec *spec,
                              const lt_servo_options *opts, lt_servo **out);
/* Disconnects and frees; NULL is allowed.  Sends nothing (the servos keep
 * their last target). */
LT_API void lt_servo_close(lt_servo *servo);

/* Disconnects if connected, then connects again as lt_servo_open() did
 * (a "usb" servo may find a different Maestro than before, and its
 * channel count with it) and re-sends every speed and acceleration set so
 * far.  Returns 0, or the errors of lt_servo_open(); on error the servo is
 * left disconnected and may be reopened again later. */
LT_API int lt_servo_reopen(lt_servo *servo);

/* 1 if connected, 0 if the device was lost, or LT_ERROR_NULL. */
LT_API int lt_servo_connected(const lt_servo *servo);

/* What the servo drives, for messages: "Pololu Mini Maestro 12 (USB
 * 1ffb:008a, serial 00012345)", "Pololu Maestro, compact protocol on
 * /dev/ttyACM0 at 9600 baud", "dry run (sends nothing)".  Owned by the
 * servo; "" for NULL. */
LT_API const char *lt_servo_name(const lt_servo *servo);

/* The backend, or LT_ERROR_NULL. */
LT_API int lt_servo_kind_of(const lt_servo *servo);

/* The number of channels: 6, 12, 18 or 24 for a Maestro over USB (by
 * product id), 24 for one on a serial port (its model is unknown), 32 for
 * an SSC-32 and for the dry run; or LT_ERROR_NULL. */
LT_API int lt_servo_channels(const lt_servo *servo);

/* The targets this backend accepts, quarter-microseconds: 0..16383
 * (Maestro, dry run) or 2000..10000 (SSC-32).  Either pointer may be
 * NULL.  Returns 0 or LT_ERROR_NULL. */
LT_API int lt_servo_target_range(const lt_servo *servo, int *min, int *max);

/* Sets one channel's target.  Returns 0, or LT_ERROR_NULL, LT_ERROR_RANGE
 * (channel or target; nothing is sent), LT_ERROR_NO_DEVICE (lost, now or
 * earlier), LT_ERROR_IO. */
LT_API int lt_servo_set_target(lt_servo *servo, int channel, int target);

/* Sets n targets as one command where the protocol has one (an SSC-32
 * command group; one write of n compact commands; n control transfers
 * over USB).  Every channel and target is checked before anything is
 * sent, so a bad one moves no servo.  1 <= n <= LT_SERVO_CHANNELS_MAX. */
LT_API int lt_servo_set_targets(lt_servo *servo, int n, const int *channels,
                                const int *targets);

/* Sets a channel's speed limit (0 = none).  A Maestro gets it at once; an
 * SSC-32 has no such setting, so the servo keeps it and sends it with each
 * move of that channel as S<speed * 25> us per second (speed * 25 must
 * not exceed LT_SSC32_SPEED_MAX).  Kept for lt_servo_reopen() in any case,
 * even when sending fails. */
LT_API int lt_servo_set_speed(lt_servo *servo, int channel, int speed);

/* Sets a channel's acceleration limit (0 = none).  The SSC-32 has none:
 * 0 is accepted, anything else is LT_ERROR_NOT_SUPPORTED. */
LT_API int lt_servo_set_accel(lt_servo *servo, int channel, int accel);

/* ---- Command log ------------------------------------------------------ */

typedef enum {
    LT_SERVO_OP_TARGET = 0,
    LT_SERVO_OP_SPEED = 1,
    LT_SERVO_OP_ACCEL = 2
} lt_servo_op;

/* One command that passed the argument checks, and what became of it. */
typedef struct {
    uint64_t seq;       /* 0, 1, 2, ... over the servo's life, so that a
                           reader sees what the ring overwrote */
    lt_servo_op op;
    int channel;
    int value;          /* target, speed or acceleration, as given */
    int result;         /* 0, or the lt_error returned */
} lt_servo_record;

/* Copies the oldest of the retained records, at most max, to out, oldest
 * first.  Every backend logs; the dry run's log is all it does.  Returns
 * the count copied, or LT_ERROR_NULL, LT_ERROR_RANGE (max < 0). */
LT_API int lt_servo_log_read(const lt_servo *servo, lt_servo_record *out,
                             int max);
/* Forgets the retained records (seq keeps counting). */
LT_API void lt_servo_log_clear(lt_servo *servo);

#ifdef __cplusplus
}
#endif

#endif /* LIBTRACK_LT_SERVO_H */

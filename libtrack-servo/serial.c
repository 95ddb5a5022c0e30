/* libtrack-servo: the serial port under the Maestro-serial and SSC-32
 * backends: opening through the caller's io functions, raw 8N1 termios,
 * and writes that never block the caller past the servo's timeout. */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "servo-private.h"

static speed_t
baud_constant(int baud)
{
    switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    default: return B0;
    }
}

static void
close_fd(lt_servo *servo, int fd)
{
    if (servo->opts.io)
        servo->opts.io->close_restricted(fd, servo->opts.user_data);
    else
        close(fd);
}

int
lt_servo_serial_open(lt_servo *servo, const char *what, const char *name,
                     int channels)
{
    const char *path = servo->spec.path;
    /* Non-blocking, so that a port that stops taking data (a full buffer,
     * a controller without power behind a USB-serial bridge) cannot stall
     * the caller's thread: lt_servo_serial_write() waits with a timeout.
     * No controlling terminal: a servo port must never deliver SIGHUP. */
    int flags = O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC;
    speed_t speed = baud_constant(servo->spec.baud);
    struct termios t;
    int fd, err;

    if (speed == B0)
        return lt_fail(LT_ERROR_RANGE, "%s: unsupported baud rate %d", path,
                       servo->spec.baud);
    if (servo->opts.io) {
        fd = servo->opts.io->open_restricted(path, flags,
                                             servo->opts.user_data);
        err = fd < 0 ? -fd : 0;
    } else {
        fd = open(path, flags);
        err = errno;
    }
    if (fd < 0)
        return lt_fail(LT_ERROR_NO_DEVICE, "cannot open %s (%s): %s%s", path,
                       what, strerror(err),
                       err == EACCES ? "; is the user in the dialout group?"
                                     : "");

    /* A caller's open_restricted may have dropped O_NONBLOCK. */
    {
        int fl = fcntl(fd, F_GETFL);

        if (fl >= 0 && !(fl & O_NONBLOCK))
            (void)fcntl(fd, F_SETFL, fl | O_NONBLOCK);
    }

    if (tcgetattr(fd, &t) < 0) {
        err = errno;
        close_fd(servo, fd);
        return lt_fail(LT_ERROR_NO_DEVICE, "%s (%s) is not a serial port: %s",
                       path, what, strerror(err));
    }
    /* Raw bytes both ways: no echo, no line editing, no CR/LF translation
     * (the SSC-32 needs its "\r" untouched, the Maestro every bit of its
     * binary commands), 8 data bits, no parity, one stop bit, no hardware
     * flow control (neither controller drives RTS/CTS), and the modem
     * lines ignored. */
    cfmakeraw(&t);
    t.c_cflag &= ~(tcflag_t)(CSIZE | PARENB | CSTOPB | CRTSCTS);
    t.c_cflag |= CS8 | CLOCAL | CREAD;
    t.c_iflag &= ~(tcflag_t)(IXON | IXOFF | IXANY);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (cfsetispeed(&t, speed) < 0 || cfsetospeed(&t, speed) < 0 ||
        tcsetattr(fd, TCSANOW, &t) < 0) {
        err = errno;
        close_fd(servo, fd);
        return lt_fail(LT_ERROR_IO, "cannot configure %s (%s) as 8N1 at %d "
                       "baud: %s", path, what, servo->spec.baud,
                       strerror(err));
    }
    /* Bytes queued before we came are not ours to send. */
    (void)tcflush(fd, TCIOFLUSH);
    servo->fd = fd;
    servo->channels = channels;
    snprintf(servo->label, sizeof servo->label, "%s on %s at %d baud", name,
             path, servo->spec.baud);
    return LT_OK;
}

void
lt_servo_serial_close(lt_servo *servo)
{
    if (servo->fd >= 0)
        close_fd(servo, servo->fd);
    servo->fd = -1;
}

static int64_t
now_ms(void)
{
    struct timespec ts;

    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

/* errno values with which a terminal says its device has gone: a USB
 * serial adapter or a Maestro unplugged (EIO after the hang-up, ENODEV,
 * ENXIO), a pty whose master closed (EIO). */
static bool
errno_is_gone(int err)
{
    return err == EIO || err == ENXIO || err == ENODEV || err == EPIPE;
}

int
lt_servo_serial_write(lt_servo *servo, const void *buf, size_t len)
{
    const uint8_t *p = buf;
    size_t off = 0;
    int64_t deadline = now_ms() + servo->opts.timeout_ms;
    bool hung_up = false;

    while (off < len) {
        ssize_t n = write(servo->fd, p + off, len - off);
        struct pollfd pfd;
        int64_t left;
        int r;

        if (n > 0) {
            off += (size_t)n;
            continue;
        }
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
            int err = errno;

            return lt_fail(errno_is_gone(err) ? LT_ERROR_NO_DEVICE
                                              : LT_ERROR_IO,
                           "writing to %s: %s", servo->spec.path,
                           strerror(err));
        }
        if (hung_up)
            return lt_fail(LT_ERROR_NO_DEVICE, "writing to %s: the port hung "
                           "up", servo->spec.path);
        left = deadline - now_ms();
        if (left <= 0)
            return lt_fail(LT_ERROR_IO, "writing to %s: timed out after %d ms "
                           "with %zu of %zu bytes sent (the device takes no "
                           "data)", servo->spec.path, servo->opts.timeout_ms,
                           off, len);
        pfd.fd = servo->fd;
        pfd.events = POLLOUT;
        pfd.revents = 0;
        r = poll(&pfd, 1, (int)left);
        if (r < 0 && errno != EINTR)
            return lt_fail(LT_ERROR_IO, "waiting for %s: %s",
                           servo->spec.path, strerror(errno));
        /* A hang-up with no room to write: try once more, so that write()
         * gives the port's own errno, then give up. */
        if (r > 0 && (pfd.revents & (POLLHUP | POLLERR | POLLNVAL)))
            hung_up = true;
    }
    return LT_OK;
}

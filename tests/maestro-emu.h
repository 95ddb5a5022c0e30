/* A Pololu Maestro that umockdev emulates in the test's process, for the
 * tests of the servo layer's USB backend (test-servo-usb.c) and of
 * pantiltsink (gst/test-pantiltsink.c): a sysfs description (attributes
 * and descriptors) plus a handler of the usbdevfs ioctls that answers
 * control transfers as the firmware would and records them, so that a test
 * checks every request, value and index sent, as libusb's own
 * tests/umockdev.c does.  The program must run under umockdev-wrapper
 * (LD_PRELOAD of libumockdev-preload).  The checks fail the current cmocka
 * test. */
#ifndef LT_MAESTRO_EMU_H
#define LT_MAESTRO_EMU_H

#include <stdbool.h>
#include <stdint.h>

#include <umockdev.h>

#define MAESTRO_EMU_MAX_LOG 256

/* One control request as the device saw it. */
typedef struct {
    uint8_t request_type, request;
    uint16_t value, index, length;
} seen_request;

/* One emulated Maestro: what it is, where it sits, what it has seen. */
typedef struct {
    const char *syspath;        /* under /sys, for the testbed */
    const char *devpath;        /* "/devices/...", for the description */
    const char *devnode;        /* /dev/bus/usb/BBB/DDD */
    int busnum, devnum;
    uint16_t product;
    int channels;
    const char *serial;
    const char *product_name;

    UMockdevIoctlBase *handler;
    GMutex lock;
    /* Everything below is shared with umockdev's handler thread. */
    seen_request log[MAESTRO_EMU_MAX_LOG];
    int log_len;          /* every control request, standard ones too */
    int submits;          /* SUBMITURB and CONTROL ioctls */
    int claims;           /* interface claims, driver detaches, resets */
    bool unplugged;       /* answer every transfer with ENODEV */
    bool stall_next;      /* stall the next vendor request */
    int target[24], speed[24], accel[24];
    GQueue pending;       /* URBs waiting to be reaped */
} maestro_emu;

/* A Maestro at devpath ("/devices/..."), node /dev/bus/usb/BUS/DEV, with
 * that product id (0x0089..0x008c; anything else is not a Maestro to
 * drive), channel count, serial number and product string.  The strings
 * must outlive the emulation. */
void emu_init(maestro_emu *emu, const char *devpath, int bus, int dev,
              uint16_t product, int channels, const char *serial,
              const char *product_name);
void emu_clear(maestro_emu *emu);

/* Plugs the device into the testbed (again, after emu_remove), its ioctl
 * handler attached first so that the node answers when it appears. */
void emu_add(UMockdevTestbed *testbed, maestro_emu *emu);
/* Takes it out of sysfs, as the kernel does when the cable goes. */
void emu_remove(UMockdevTestbed *testbed, maestro_emu *emu);
/* true: every transfer fails with ENODEV, as once the cable has gone but
 * before the device has left sysfs. */
void emu_set_unplugged(maestro_emu *emu, bool unplugged);

/* The next vendor request the device has seen from index *from on is
 * exactly this one (request type 0x40, no data stage); *from moves past
 * it.  Standard requests (string descriptors read while opening) are
 * skipped. */
void emu_expect_vendor(maestro_emu *emu, int *from, int request, int value,
                       int index);
/* No vendor request since index from. */
void emu_expect_no_more(maestro_emu *emu, int from);
/* Control requests seen so far, and ioctls that submitted one. */
int emu_log_len(maestro_emu *emu);
int emu_submits(maestro_emu *emu);

#endif /* LT_MAESTRO_EMU_H */

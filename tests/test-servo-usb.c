/* The Maestro's native-USB backend through the real libusb, against Pololu
 * Maestros that umockdev emulates in this process: each device is a sysfs
 * description written here (attributes and descriptors) plus a handler of
 * the usbdevfs ioctls that answers control transfers as the firmware
 * would and records them, so that each test checks every request, value
 * and index the servo layer sent.  Must run under umockdev-wrapper
 * (LD_PRELOAD of libumockdev-preload), which tests/meson.build arranges. */
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <libusb.h>
#include <linux/usbdevice_fs.h>
#include <sys/ioctl.h>
#include <umockdev.h>

#include <libtrack/libtrack.h>

#define MAX_LOG 256

/* One control request as the device saw it. */
typedef struct {
    uint8_t request_type, request;
    uint16_t value, index, length;
} seen_request;

/* A URB waiting to be reaped, with the outcome to report. */
typedef struct {
    UMockdevIoctlData *urb;
    int status;
    int actual_length;
} pending_urb;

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
    seen_request log[MAX_LOG];
    int log_len;          /* every control request, standard ones too */
    int submits;          /* SUBMITURB and CONTROL ioctls */
    int claims;           /* interface claims, driver detaches, resets */
    bool unplugged;       /* answer every transfer with ENODEV */
    bool stall_next;      /* stall the next vendor request */
    int target[24], speed[24], accel[24];
    GQueue pending;
} maestro_emu;

typedef struct {
    UMockdevTestbed *testbed;
    maestro_emu a, b, boot;
} fixture;

/* ---- The emulated firmware ----------------------------------------- */

static int
string_descriptor(const maestro_emu *emu, int index, uint8_t *out, int max)
{
    uint8_t d[2 + 2 * 126];
    const char *s = NULL;
    int len;

    switch (index) {
    case 0:   /* the language list: US English only */
        d[0] = 4;
        d[1] = LIBUSB_DT_STRING;
        d[2] = 0x09;
        d[3] = 0x04;
        len = 4;
        goto copy;
    case 1: s = "Pololu Corporation"; break;
    case 2: s = emu->product_name; break;
    case 3: s = emu->serial; break;
    default: return -EPIPE;
    }
    len = 2;
    for (const char *c = s; *c && len < (int)sizeof d; c++) {
        d[len++] = (uint8_t)*c;   /* UTF-16LE of ASCII */
        d[len++] = 0;
    }
    d[0] = (uint8_t)len;
    d[1] = LIBUSB_DT_STRING;
copy:
    if (len > max)
        len = max;
    memcpy(out, d, (size_t)len);
    return len;
}

/* Answers one control request as a Maestro does: the vendor requests that
 * set a target or a servo variable, and string descriptors; anything else
 * stalls.  Returns the data stage's length or a negative errno (-EPIPE is
 * a stall).  Called with emu->lock held. */
static int
firmware_control(maestro_emu *emu, const uint8_t *setup, uint8_t *data)
{
    seen_request r;

    r.request_type = setup[0];
    r.request = setup[1];
    r.value = (uint16_t)(setup[2] | setup[3] << 8);
    r.index = (uint16_t)(setup[4] | setup[5] << 8);
    r.length = (uint16_t)(setup[6] | setup[7] << 8);
    if (emu->log_len < MAX_LOG)
        emu->log[emu->log_len++] = r;

    if (r.request_type == 0x80 && r.request == LIBUSB_REQUEST_GET_DESCRIPTOR &&
        (r.value >> 8) == LIBUSB_DT_STRING)
        return string_descriptor(emu, r.value & 0xff, data, r.length);

    if (r.request_type == 0x40) {
        int ch = r.index & 0x7f;

        if (emu->stall_next) {
            emu->stall_next = false;
            return -EPIPE;
        }
        if (r.length != 0 || ch >= emu->channels)
            return -EPIPE;
        if (r.request == 0x85 && r.index < 0x80) {
            emu->target[ch] = r.value;
            return 0;
        }
        if (r.request == 0x84) {
            if (r.index & 0x80)
                emu->accel[ch] = r.value;
            else
                emu->speed[ch] = r.value;
            return 0;
        }
    }
    return -EPIPE;
}

static gboolean
handle_ioctl(UMockdevIoctlBase *handler, UMockdevIoctlClient *client,
             gpointer user_data)
{
    maestro_emu *emu = user_data;
    gulong request = umockdev_ioctl_client_get_request(client);
    UMockdevIoctlData *arg = umockdev_ioctl_client_get_arg(client);

    (void)handler;
    switch (request) {
    case USBDEVFS_GET_CAPABILITIES: {
        guint32 caps = USBDEVFS_CAP_ZERO_PACKET |
                       USBDEVFS_CAP_BULK_CONTINUATION |
                       USBDEVFS_CAP_NO_PACKET_SIZE_LIM |
                       USBDEVFS_CAP_REAP_AFTER_DISCONNECT;
        UMockdevIoctlData *d = umockdev_ioctl_data_resolve(arg, 0,
                                                           sizeof caps,
                                                           NULL);

        memcpy(d->data, &caps, sizeof caps);
        g_object_unref(d);
        umockdev_ioctl_client_complete(client, 0, 0);
        return TRUE;
    }

    case USBDEVFS_CLAIMINTERFACE:
    case USBDEVFS_RELEASEINTERFACE:
    case USBDEVFS_DISCONNECT_CLAIM:
    case USBDEVFS_IOCTL:
    case USBDEVFS_SETINTERFACE:
    case USBDEVFS_SETCONFIGURATION:
    case USBDEVFS_RESET:
        g_mutex_lock(&emu->lock);
        emu->claims++;
        g_mutex_unlock(&emu->lock);
        umockdev_ioctl_client_complete(client, 0, 0);
        return TRUE;

    case USBDEVFS_CONTROL: {
        /* The synchronous form, which libusb does not use today; answered
         * the same way in case it does one day. */
        UMockdevIoctlData *c, *buf = NULL;
        struct usbdevfs_ctrltransfer *ct;
        uint8_t setup[8];
        int ret;

        c = umockdev_ioctl_data_resolve(arg, 0, sizeof *ct, NULL);
        /* umockdev's copies come from g_malloc(), aligned for anything. */
        ct = (void *)c->data;
        if (ct->wLength)
            buf = umockdev_ioctl_data_resolve(c,
                offsetof(struct usbdevfs_ctrltransfer, data), ct->wLength,
                NULL);
        setup[0] = ct->bRequestType;
        setup[1] = ct->bRequest;
        setup[2] = (uint8_t)ct->wValue;
        setup[3] = (uint8_t)(ct->wValue >> 8);
        setup[4] = (uint8_t)ct->wIndex;
        setup[5] = (uint8_t)(ct->wIndex >> 8);
        setup[6] = (uint8_t)ct->wLength;
        setup[7] = (uint8_t)(ct->wLength >> 8);
        g_mutex_lock(&emu->lock);
        emu->submits++;
        ret = emu->unplugged ? -ENODEV
                             : firmware_control(emu, setup,
                                                buf ? buf->data : setup);
        g_mutex_unlock(&emu->lock);
        if (buf)
            g_object_unref(buf);
        g_object_unref(c);
        if (ret < 0)
            umockdev_ioctl_client_complete(client, -1, -ret);
        else
            umockdev_ioctl_client_complete(client, ret, 0);
        return TRUE;
    }

    case USBDEVFS_SUBMITURB: {
        UMockdevIoctlData *urb_data, *buf;
        struct usbdevfs_urb *urb;
        pending_urb *p;
        int ret;

        urb_data = umockdev_ioctl_data_resolve(arg, 0, sizeof *urb, NULL);
        urb = (void *)urb_data->data;
        g_mutex_lock(&emu->lock);
        emu->submits++;
        if (emu->unplugged) {
            /* What the kernel says once the device has gone. */
            g_mutex_unlock(&emu->lock);
            g_object_unref(urb_data);
            umockdev_ioctl_client_complete(client, -1, ENODEV);
            return TRUE;
        }
        if (urb->type != USBDEVFS_URB_TYPE_CONTROL || urb->endpoint != 0 ||
            urb->buffer_length < 8) {
            g_mutex_unlock(&emu->lock);
            g_object_unref(urb_data);
            umockdev_ioctl_client_complete(client, -1, EINVAL);
            return TRUE;
        }
        /* The buffer is the 8-byte setup packet, then the data stage. */
        buf = umockdev_ioctl_data_resolve(urb_data,
                                          offsetof(struct usbdevfs_urb,
                                                   buffer),
                                          (gsize)urb->buffer_length, NULL);
        if (8 + (buf->data[6] | buf->data[7] << 8) > urb->buffer_length) {
            /* wLength beyond the buffer: the kernel refuses it too. */
            g_object_unref(buf);
            g_mutex_unlock(&emu->lock);
            g_object_unref(urb_data);
            umockdev_ioctl_client_complete(client, -1, EINVAL);
            return TRUE;
        }
        ret = firmware_control(emu, buf->data, buf->data + 8);
        g_object_unref(buf);
        p = g_new0(pending_urb, 1);
        p->urb = urb_data;   /* kept until reaped */
        p->status = ret < 0 ? ret : 0;
        p->actual_length = ret < 0 ? 0 : ret;
        g_queue_push_tail(&emu->pending, p);
        g_mutex_unlock(&emu->lock);
        umockdev_ioctl_client_complete(client, 0, 0);
        return TRUE;
    }

    case USBDEVFS_REAPURB:
    case USBDEVFS_REAPURBNDELAY: {
        UMockdevIoctlData *ptr;
        struct usbdevfs_urb *urb;
        pending_urb *p;

        g_mutex_lock(&emu->lock);
        p = g_queue_pop_head(&emu->pending);
        g_mutex_unlock(&emu->lock);
        if (!p) {
            umockdev_ioctl_client_complete(client, -1, EAGAIN);
            return TRUE;
        }
        urb = (void *)p->urb->data;
        urb->status = p->status;
        urb->actual_length = p->actual_length;
        /* Hand the client its own URB pointer back. */
        ptr = umockdev_ioctl_data_resolve(arg, 0, sizeof(void *), NULL);
        umockdev_ioctl_data_set_ptr(ptr, 0, p->urb);
        g_object_unref(ptr);
        g_object_unref(p->urb);
        g_free(p);
        umockdev_ioctl_client_complete(client, 0, 0);
        return TRUE;
    }

    case USBDEVFS_DISCARDURB:
        /* Every URB completes at once, so none is ever in flight. */
        umockdev_ioctl_client_complete(client, -1, EINVAL);
        return TRUE;

    default:
        return FALSE;
    }
}

/* ---- Devices in the testbed --------------------------------------- */

/* A Maestro's descriptors as sysfs "descriptors" holds them: the device
 * descriptor, then the configuration with its interfaces: 0 the native
 * vendor interface (no endpoints; everything goes through endpoint 0),
 * then one CDC ACM function (an association, a communication interface
 * with an interrupt endpoint, a data interface with two bulk endpoints)
 * standing for the Command Port that cdc_acm binds.  The real firmware
 * has a second ACM function (the TTL Port); one shows the point. */
static size_t
descriptors(const maestro_emu *emu, uint8_t *d)
{
    static const uint8_t config[] = {
        9, LIBUSB_DT_CONFIG, 65, 0, 3, 1, 0, 0x80, 50,
        9, LIBUSB_DT_INTERFACE, 0, 0, 0, 0xff, 0, 0, 0,
        8, 0x0b /* interface association */, 1, 2, 2, 2, 1, 0,
        9, LIBUSB_DT_INTERFACE, 1, 0, 1, 2, 2, 1, 0,
        7, LIBUSB_DT_ENDPOINT, 0x81, 3, 10, 0, 1,
        9, LIBUSB_DT_INTERFACE, 2, 0, 2, 0x0a, 0, 0, 0,
        7, LIBUSB_DT_ENDPOINT, 0x82, 2, 64, 0, 0,
        7, LIBUSB_DT_ENDPOINT, 0x02, 2, 64, 0, 0,
    };
    const uint8_t device[18] = {
        18, LIBUSB_DT_DEVICE, 0x00, 0x02, 0xef, 0x02, 0x01, 8,
        0xfb, 0x1f, (uint8_t)emu->product, (uint8_t)(emu->product >> 8),
        0x07, 0x01, 1, 2, 3, 1,
    };

    assert_int_equal(sizeof config, 65);
    memcpy(d, device, sizeof device);
    memcpy(d + sizeof device, config, sizeof config);
    return sizeof device + sizeof config;
}

static void
add_device(fixture *f, maestro_emu *emu)
{
    uint8_t desc[128];
    size_t n = descriptors(emu, desc);
    GString *s = g_string_new(NULL);
    GError *err = NULL;

    /* The handler first, so that the node already answers when the
     * device appears. */
    if (!emu->handler) {
        emu->handler = umockdev_ioctl_base_new();
        g_signal_connect(emu->handler, "handle-ioctl",
                         G_CALLBACK(handle_ioctl), emu);
        assert_true(umockdev_testbed_attach_ioctl(f->testbed, emu->devnode,
                                                  emu->handler, &err));
    }
    g_string_append_printf(s,
        "P: %s\n"
        "N: %s\n"
        "E: SUBSYSTEM=usb\n"
        "E: DEVTYPE=usb_device\n"
        "E: DRIVER=usb\n"
        "E: DEVNAME=%s\n"
        "E: BUSNUM=%03d\n"
        "E: DEVNUM=%03d\n"
        "E: PRODUCT=1ffb/%x/107\n"
        "A: busnum=%d\\n\n"
        "A: devnum=%d\\n\n"
        "A: speed=12\\n\n"
        "A: bConfigurationValue=1\\n\n"
        "A: bNumConfigurations=1\\n\n"
        "A: idVendor=1ffb\\n\n"
        "A: idProduct=%04x\\n\n"
        "A: manufacturer=Pololu Corporation\\n\n"
        "A: product=%s\\n\n"
        "A: serial=%s\\n\n"
        "H: descriptors=",
        emu->devpath, emu->devnode + 5, emu->devnode, emu->busnum,
        emu->devnum, emu->product, emu->busnum, emu->devnum, emu->product,
        emu->product_name, emu->serial);
    for (size_t i = 0; i < n; i++)
        g_string_append_printf(s, "%02X", desc[i]);
    g_string_append(s, "\n");
    assert_true(umockdev_testbed_add_from_string(f->testbed, s->str, &err));
    g_string_free(s, TRUE);
}

static void
remove_device(fixture *f, maestro_emu *emu)
{
    umockdev_testbed_uevent(f->testbed, emu->syspath, "remove");
    umockdev_testbed_remove_device(f->testbed, emu->syspath);
}

static void
emu_init(maestro_emu *emu, const char *devpath, int bus, int dev,
         uint16_t product, int channels, const char *serial,
         const char *product_name)
{
    memset(emu, 0, sizeof *emu);
    emu->devpath = devpath;
    emu->syspath = g_strconcat("/sys", devpath, NULL);
    emu->devnode = g_strdup_printf("/dev/bus/usb/%03d/%03d", bus, dev);
    emu->busnum = bus;
    emu->devnum = dev;
    emu->product = product;
    emu->channels = channels;
    emu->serial = serial;
    emu->product_name = product_name;
    g_mutex_init(&emu->lock);
    g_queue_init(&emu->pending);
}

static void
emu_clear(maestro_emu *emu)
{
    pending_urb *p;

    while ((p = g_queue_pop_head(&emu->pending))) {
        g_object_unref(p->urb);
        g_free(p);
    }
    g_clear_object(&emu->handler);
    g_free((char *)emu->syspath);
    g_free((char *)emu->devnode);
    g_mutex_clear(&emu->lock);
}

static int
setup(void **state)
{
    fixture *f = g_new0(fixture, 1);

    f->testbed = umockdev_testbed_new();
    emu_init(&f->a, "/devices/pci0000:00/0000:00:14.0/usb1/1-2", 1, 5,
             0x008a, 12, "00012345",
             "Pololu Mini Maestro 12-Channel USB Servo Controller");
    emu_init(&f->b, "/devices/pci0000:00/0000:00:14.0/usb1/1-3", 1, 6,
             0x0089, 6, "00099999",
             "Pololu Micro Maestro 6-Servo Controller");
    emu_init(&f->boot, "/devices/pci0000:00/0000:00:14.0/usb1/1-4", 1, 7,
             0x0088, 0, "00055555", "Pololu Maestro bootloader");
    add_device(f, &f->a);
    *state = f;
    return 0;
}

static int
teardown(void **state)
{
    fixture *f = *state;

    g_clear_object(&f->testbed);
    emu_clear(&f->a);
    emu_clear(&f->b);
    emu_clear(&f->boot);
    g_free(f);
    return 0;
}

/* ---- Checks --------------------------------------------------------- */

/* The vendor requests the device has seen since index *from, one by one;
 * *from moves past the one checked.  Standard requests (string
 * descriptors read while opening) are skipped. */
static void
expect_vendor(maestro_emu *emu, int *from, int request, int value, int index)
{
    seen_request r;
    bool found = false;

    g_mutex_lock(&emu->lock);
    while (*from < emu->log_len) {
        r = emu->log[(*from)++];
        if (r.request_type & 0x60) {   /* vendor or class */
            found = true;
            break;
        }
    }
    g_mutex_unlock(&emu->lock);
    assert_true(found);
    assert_int_equal(r.request_type, 0x40);
    assert_int_equal(r.request, request);
    assert_int_equal(r.value, value);
    assert_int_equal(r.index, index);
    assert_int_equal(r.length, 0);
}

static void
expect_no_more(maestro_emu *emu, int from)
{
    g_mutex_lock(&emu->lock);
    for (int i = from; i < emu->log_len; i++)
        assert_int_equal(emu->log[i].request_type & 0x60, 0);
    g_mutex_unlock(&emu->lock);
}

static int
log_len(maestro_emu *emu)
{
    int n;

    g_mutex_lock(&emu->lock);
    n = emu->log_len;
    g_mutex_unlock(&emu->lock);
    return n;
}

static int
submits(maestro_emu *emu)
{
    int n;

    g_mutex_lock(&emu->lock);
    n = emu->submits;
    g_mutex_unlock(&emu->lock);
    return n;
}

/* ---- Tests ------------------------------------------------------------ */

static void
test_environment(void **state)
{
    libusb_context *ctx;
    libusb_device **list;
    ssize_t n;

    (void)state;
    /* Without the preload library the tests would reach the real bus. */
    assert_true(umockdev_in_mock_environment());
    assert_int_equal(libusb_init(&ctx), 0);
    n = libusb_get_device_list(ctx, &list);
    assert_int_equal(n, 1);
    libusb_free_device_list(list, 1);
    libusb_exit(ctx);
}

static void
test_open_and_commands(void **state)
{
    fixture *f = *state;
    lt_servo *servo;
    int from, before, ch[2] = { 0, 1 }, tgt[2] = { 4000, 8000 };
    lt_servo_record rec[16];

    assert_int_equal(lt_servo_open("usb", NULL, &servo), 0);
    assert_string_equal(lt_servo_name(servo), "Pololu Mini Maestro 12 "
                        "(USB 1ffb:008a, serial 00012345)");
    assert_int_equal(lt_servo_channels(servo), 12);
    assert_int_equal(lt_servo_kind_of(servo), LT_SERVO_MAESTRO_USB);
    assert_int_equal(lt_servo_connected(servo), 1);

    /* Opening read the serial number: the language list, then string 3
     * in US English; and sent nothing else. */
    g_mutex_lock(&f->a.lock);
    assert_int_equal(f->a.log_len, 2);
    assert_int_equal(f->a.log[0].request_type, 0x80);
    assert_int_equal(f->a.log[0].request, 6);
    assert_int_equal(f->a.log[0].value, 0x0300);
    assert_int_equal(f->a.log[1].value, 0x0303);
    assert_int_equal(f->a.log[1].index, 0x0409);
    g_mutex_unlock(&f->a.lock);
    from = log_len(&f->a);

    assert_int_equal(lt_servo_set_target(servo, 0, 6000), 0);
    expect_vendor(&f->a, &from, 0x85, 6000, 0);
    assert_int_equal(lt_servo_set_speed(servo, 1, 140), 0);
    expect_vendor(&f->a, &from, 0x84, 140, 1);
    assert_int_equal(lt_servo_set_accel(servo, 1, 4), 0);
    expect_vendor(&f->a, &from, 0x84, 4, 0x81);
    assert_int_equal(lt_servo_set_targets(servo, 2, ch, tgt), 0);
    expect_vendor(&f->a, &from, 0x85, 4000, 0);
    expect_vendor(&f->a, &from, 0x85, 8000, 1);
    assert_int_equal(lt_servo_set_target(servo, 11, 16383), 0);
    expect_vendor(&f->a, &from, 0x85, 16383, 11);
    assert_int_equal(lt_servo_set_target(servo, 2, 0), 0);
    expect_vendor(&f->a, &from, 0x85, 0, 2);

    /* The emulated firmware took them. */
    assert_int_equal(f->a.target[0], 4000);
    assert_int_equal(f->a.target[1], 8000);
    assert_int_equal(f->a.speed[1], 140);
    assert_int_equal(f->a.accel[1], 4);

    /* Refused values never reach the bus. */
    before = submits(&f->a);
    assert_int_equal(lt_servo_set_target(servo, 0, 16384), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_target(servo, 0, -1), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_target(servo, 12, 6000), LT_ERROR_RANGE);
    assert_non_null(strstr(lt_last_error(), "channel 12 is outside 0..11"));
    assert_int_equal(lt_servo_set_speed(servo, 0, 16384), LT_ERROR_RANGE);
    assert_int_equal(lt_servo_set_accel(servo, 0, 256), LT_ERROR_RANGE);
    tgt[1] = 20000;
    assert_int_equal(lt_servo_set_targets(servo, 2, ch, tgt),
                     LT_ERROR_RANGE);
    assert_int_equal(submits(&f->a), before);
    expect_no_more(&f->a, from);

    /* No interface was claimed and no driver detached. */
    assert_int_equal(f->a.claims, 0);

    assert_int_equal(lt_servo_log_read(servo, rec, 16), 7);
    assert_int_equal(rec[0].op, LT_SERVO_OP_TARGET);
    assert_int_equal(rec[0].value, 6000);
    assert_int_equal(rec[2].op, LT_SERVO_OP_ACCEL);
    assert_int_equal(rec[6].channel, 2);
    for (int i = 0; i < 7; i++) {
        assert_int_equal(rec[i].seq, (uint64_t)i);
        assert_int_equal(rec[i].result, 0);
    }
    lt_servo_close(servo);
}

/* The pan-tilt law drives the servos: a target off to the right of a
 * 640 x 480 frame steps pan by 5 degrees (+50 us, 200 quarter-us) each
 * frame, tilt stays at neutral; the device sees exactly those. */
static void
test_pantilt_moves(void **state)
{
    fixture *f = *state;
    lt_pantilt_config cfg;
    lt_pantilt *pt;
    lt_pantilt_command cmd;
    lt_servo *servo;
    int from, ch[2] = { 0, 1 }, tgt[2];

    assert_int_equal(lt_servo_open("usb", NULL, &servo), 0);
    from = log_len(&f->a);
    lt_pantilt_config_init(&cfg, 640, 480);
    assert_int_equal(lt_pantilt_new(&cfg, &pt), 0);
    for (int frame = 1; frame <= 3; frame++) {
        assert_int_equal(lt_pantilt_update(pt, 640, 480, 600.0, 240.0, &cmd),
                         1);
        tgt[0] = cmd.pan_qus;
        tgt[1] = cmd.tilt_qus;
        assert_int_equal(lt_servo_set_targets(servo, 2, ch, tgt), 0);
        expect_vendor(&f->a, &from, 0x85, 6000 + 200 * frame, 0);
        expect_vendor(&f->a, &from, 0x85, 6000, 1);
    }
    /* In the dead band: no move, so nothing to send. */
    assert_int_equal(lt_pantilt_update(pt, 640, 480, 320.0, 240.0, &cmd), 0);
    expect_no_more(&f->a, from);
    lt_pantilt_free(pt);
    lt_servo_close(servo);
}

static void
test_select_by_serial(void **state)
{
    fixture *f = *state;
    lt_servo *servo;
    int from_a, from_b;

    add_device(f, &f->b);
    /* A Maestro in its bootloader (product 0x0088) is not one to drive,
     * nor even to open. */
    add_device(f, &f->boot);
    from_a = log_len(&f->a);
    from_b = log_len(&f->b);
    assert_int_equal(lt_servo_open("usb:00099999", NULL, &servo), 0);
    assert_string_equal(lt_servo_name(servo), "Pololu Micro Maestro 6 "
                        "(USB 1ffb:0089, serial 00099999)");
    assert_int_equal(lt_servo_channels(servo), 6);
    from_b = log_len(&f->b);
    assert_int_equal(lt_servo_set_target(servo, 5, 7000), 0);
    expect_vendor(&f->b, &from_b, 0x85, 7000, 5);
    assert_int_equal(lt_servo_set_target(servo, 6, 7000), LT_ERROR_RANGE);
    expect_no_more(&f->a, from_a);
    lt_servo_close(servo);

    assert_int_equal(lt_servo_open("usb:00012345", NULL, &servo), 0);
    assert_int_equal(lt_servo_channels(servo), 12);
    from_a = log_len(&f->a);
    assert_int_equal(lt_servo_set_target(servo, 11, 5000), 0);
    expect_vendor(&f->a, &from_a, 0x85, 5000, 11);
    lt_servo_close(servo);

    assert_int_equal(lt_servo_open("usb:424242", NULL, &servo),
                     LT_ERROR_NO_DEVICE);
    assert_null(servo);
    assert_non_null(strstr(lt_last_error(), "no Pololu Maestro with serial "
                           "number 424242 found (found: "));
    assert_non_null(strstr(lt_last_error(), "00012345"));
    assert_non_null(strstr(lt_last_error(), "00099999"));
    assert_null(strstr(lt_last_error(), "00055555"));
    assert_int_equal(log_len(&f->boot), 0);
    assert_int_equal(submits(&f->boot), 0);
}

static void
test_no_device(void **state)
{
    fixture *f = *state;
    lt_servo *servo = (lt_servo *)&servo;

    remove_device(f, &f->a);
    assert_int_equal(lt_servo_open("usb", NULL, &servo), LT_ERROR_NO_DEVICE);
    assert_null(servo);
    assert_string_equal(lt_last_error(), "lt_servo_open: no Pololu Maestro "
                        "(USB 1ffb:0089/008a/008b/008c) found");
    assert_int_equal(lt_servo_open("usb:00012345", NULL, &servo),
                     LT_ERROR_NO_DEVICE);
    assert_string_equal(lt_last_error(), "lt_servo_open: no Pololu Maestro "
                        "with serial number 00012345 found (found: none)");
}

/* Pulled out while in use, then plugged back in. */
static void
test_unplug_and_reconnect(void **state)
{
    fixture *f = *state;
    lt_servo *servo;
    lt_servo_record rec[32];
    int from, before, n;

    assert_int_equal(lt_servo_open("usb", NULL, &servo), 0);
    assert_int_equal(lt_servo_set_speed(servo, 0, 50), 0);
    assert_int_equal(lt_servo_set_accel(servo, 1, 3), 0);
    assert_int_equal(lt_servo_set_target(servo, 0, 6000), 0);

    /* The cable goes: the kernel fails the next transfer with ENODEV. */
    g_mutex_lock(&f->a.lock);
    f->a.unplugged = true;
    g_mutex_unlock(&f->a.lock);
    assert_int_equal(lt_servo_set_target(servo, 0, 6400), LT_ERROR_NO_DEVICE);
    assert_int_equal(lt_servo_connected(servo), 0);
    assert_non_null(strstr(lt_last_error(), "lt_servo_set_target: "));
    assert_non_null(strstr(lt_last_error(), "No such device"));

    /* While lost, commands fail at once without touching the bus; a speed
     * set meanwhile is kept for the reconnection. */
    before = submits(&f->a);
    assert_int_equal(lt_servo_set_target(servo, 0, 6800), LT_ERROR_NO_DEVICE);
    assert_non_null(strstr(lt_last_error(), "was disconnected"));
    assert_int_equal(lt_servo_set_speed(servo, 2, 77), LT_ERROR_NO_DEVICE);
    assert_int_equal(submits(&f->a), before);

    /* The device leaves sysfs: reconnecting finds nothing. */
    remove_device(f, &f->a);
    assert_int_equal(lt_servo_reopen(servo), LT_ERROR_NO_DEVICE);
    assert_string_equal(lt_last_error(), "lt_servo_reopen: no Pololu Maestro "
                        "(USB 1ffb:0089/008a/008b/008c) found");
    assert_int_equal(lt_servo_connected(servo), 0);
    assert_int_equal(lt_servo_set_target(servo, 0, 6000), LT_ERROR_NO_DEVICE);

    /* Back again (a power cycle: the firmware forgot its settings). */
    g_mutex_lock(&f->a.lock);
    f->a.unplugged = false;
    f->a.speed[0] = f->a.accel[1] = f->a.speed[2] = 0;
    g_mutex_unlock(&f->a.lock);
    add_device(f, &f->a);
    from = log_len(&f->a);
    assert_int_equal(lt_servo_reopen(servo), 0);
    assert_int_equal(lt_servo_connected(servo), 1);
    /* The reconnection re-sent the speeds and the acceleration, in channel
     * order, the one set while lost included. */
    expect_vendor(&f->a, &from, 0x84, 50, 0);
    expect_vendor(&f->a, &from, 0x84, 3, 0x81);
    expect_vendor(&f->a, &from, 0x84, 77, 2);
    expect_no_more(&f->a, from);
    assert_int_equal(f->a.speed[0], 50);
    assert_int_equal(f->a.accel[1], 3);
    assert_int_equal(lt_servo_set_target(servo, 0, 6800), 0);
    expect_vendor(&f->a, &from, 0x85, 6800, 0);

    /* The log tells the story. */
    n = lt_servo_log_read(servo, rec, 32);
    assert_int_equal(n, 11);
    assert_int_equal(rec[3].value, 6400);
    assert_int_equal(rec[3].result, LT_ERROR_NO_DEVICE);
    assert_int_equal(rec[4].result, LT_ERROR_NO_DEVICE);
    assert_int_equal(rec[5].op, LT_SERVO_OP_SPEED);
    assert_int_equal(rec[5].result, LT_ERROR_NO_DEVICE);
    assert_int_equal(rec[6].result, LT_ERROR_NO_DEVICE);  /* while removed */
    assert_int_equal(rec[7].op, LT_SERVO_OP_SPEED);       /* replay */
    assert_int_equal(rec[7].result, 0);
    assert_int_equal(rec[10].value, 6800);
    assert_int_equal(rec[10].result, 0);
    lt_servo_close(servo);
}

/* A stalled request is an I/O error on a device that is still there. */
static void
test_stall(void **state)
{
    fixture *f = *state;
    lt_servo *servo;
    int from;

    assert_int_equal(lt_servo_open("usb", NULL, &servo), 0);
    from = log_len(&f->a);
    g_mutex_lock(&f->a.lock);
    f->a.stall_next = true;
    g_mutex_unlock(&f->a.lock);
    assert_int_equal(lt_servo_set_target(servo, 3, 6000), LT_ERROR_IO);
    assert_non_null(strstr(lt_last_error(), "request 0x85 (value 6000, "
                           "index 0x03) failed: Pipe error"));
    assert_int_equal(lt_servo_connected(servo), 1);
    expect_vendor(&f->a, &from, 0x85, 6000, 3);
    assert_int_equal(lt_servo_set_target(servo, 3, 6000), 0);
    expect_vendor(&f->a, &from, 0x85, 6000, 3);
    lt_servo_close(servo);
}

/* A caller's libusb context is used and left alone. */
static void
test_caller_context(void **state)
{
    fixture *f = *state;
    libusb_context *ctx;
    libusb_device **list;
    lt_servo_options opts;
    lt_servo *servo;
    int from;

    assert_int_equal(libusb_init(&ctx), 0);
    lt_servo_options_init(&opts);
    opts.usb_context = ctx;
    opts.timeout_ms = 100;
    assert_int_equal(lt_servo_open("usb:00012345", &opts, &servo), 0);
    from = log_len(&f->a);
    assert_int_equal(lt_servo_set_target(servo, 4, 4800), 0);
    expect_vendor(&f->a, &from, 0x85, 4800, 4);
    assert_int_equal(lt_servo_reopen(servo), 0);
    assert_int_equal(lt_servo_set_target(servo, 4, 5200), 0);
    expect_vendor(&f->a, &from, 0x85, 5200, 4);
    lt_servo_close(servo);
    /* Still usable after the servo is gone. */
    assert_int_equal(libusb_get_device_list(ctx, &list), 1);
    libusb_free_device_list(list, 1);
    libusb_exit(ctx);
}

int
main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_environment, setup, teardown),
        cmocka_unit_test_setup_teardown(test_open_and_commands, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_pantilt_moves, setup, teardown),
        cmocka_unit_test_setup_teardown(test_select_by_serial, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_no_device, setup, teardown),
        cmocka_unit_test_setup_teardown(test_unplug_and_reconnect, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_stall, setup, teardown),
        cmocka_unit_test_setup_teardown(test_caller_context, setup, teardown),
    };

    /* Not umockdev_in_mock_environment(): it answers for the testbed in
     * place at its first call, and caches that answer. */
    if (!getenv("LD_PRELOAD") ||
        !strstr(getenv("LD_PRELOAD"), "libumockdev-preload")) {
        fprintf(stderr, "test-servo-usb: run me under umockdev-wrapper "
                "(LD_PRELOAD=libumockdev-preload.so.0), as meson test "
                "does\n");
        return 1;
    }
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* A Pololu Maestro emulated by umockdev (maestro-emu.h). */
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>
#include <libusb.h>
#include <linux/usbdevice_fs.h>
#include <sys/ioctl.h>

#include "maestro-emu.h"

/* A URB waiting to be reaped, with the outcome to report. */
typedef struct {
    UMockdevIoctlData *urb;
    int status;
    int actual_length;
} pending_urb;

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
    if (emu->log_len < MAESTRO_EMU_MAX_LOG)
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

void
emu_add(UMockdevTestbed *testbed, maestro_emu *emu)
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
        assert_true(umockdev_testbed_attach_ioctl(testbed, emu->devnode,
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
    assert_true(umockdev_testbed_add_from_string(testbed, s->str, &err));
    g_string_free(s, TRUE);
}

void
emu_set_unplugged(maestro_emu *emu, bool unplugged)
{
    g_mutex_lock(&emu->lock);
    emu->unplugged = unplugged;
    g_mutex_unlock(&emu->lock);
}

void
emu_remove(UMockdevTestbed *testbed, maestro_emu *emu)
{
    umockdev_testbed_uevent(testbed, emu->syspath, "remove");
    umockdev_testbed_remove_device(testbed, emu->syspath);
}

void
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

void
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
/* ---- Checks --------------------------------------------------------- */

/* The vendor requests the device has seen since index *from, one by one;
 * *from moves past the one checked.  Standard requests (string
 * descriptors read while opening) are skipped. */
void
emu_expect_vendor(maestro_emu *emu, int *from, int request, int value,
                  int index)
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

void
emu_expect_no_more(maestro_emu *emu, int from)
{
    g_mutex_lock(&emu->lock);
    for (int i = from; i < emu->log_len; i++)
        assert_int_equal(emu->log[i].request_type & 0x60, 0);
    g_mutex_unlock(&emu->lock);
}

int
emu_log_len(maestro_emu *emu)
{
    int n;

    g_mutex_lock(&emu->lock);
    n = emu->log_len;
    g_mutex_unlock(&emu->lock);
    return n;
}

int
emu_submits(maestro_emu *emu)
{
    int n;

    g_mutex_lock(&emu->lock);
    n = emu->submits;
    g_mutex_unlock(&emu->lock);
    return n;
}

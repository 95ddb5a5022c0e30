/* GLib's locks, made visible to ThreadSanitizer where our plugin takes
 * them.
 *
 * TSan knows pthread's mutexes, condition variables and read-write locks
 * through its interceptors, but on Linux GLib implements GMutex and GCond
 * itself, on futexes, inside libglib-2.0 (which Debian does not build with
 * TSan).  A field that an element guards with GST_OBJECT_LOCK (a GMutex)
 * would then look unguarded, and every property set from an application
 * thread would be reported as a race with the streaming thread.
 *
 * So the TSan test program defines g_mutex_lock, g_mutex_trylock,
 * g_mutex_unlock, g_cond_wait and g_cond_wait_until itself: an
 * executable's symbols come first in the dynamic linker's search, so every
 * library's call lands here.  Each calls GLib's own (dlsym(RTLD_NEXT)),
 * and when the call comes from our plugin (its return address lies in
 * libgstlibtrack.so) tells TSan of the happens-before edge the lock makes,
 * as its pthread interceptors do: a release on the mutex's address before
 * it is unlocked, an acquire after it is locked, and both around a wait.
 * The locking itself is still GLib's.
 *
 * Only our plugin's calls: GObject and GStreamer take global GMutexes on
 * every property set, signal emission and message (GObject's notify and
 * signal locks, the param-spec pool, ...), in the streaming thread as in
 * the application's.  Told of those too, TSan would see every thread
 * ordered after every other one many times a frame, and a field that our
 * code reads without its lock would never be reported (a read of alpha
 * moved out of GST_OBJECT_LOCK in templatetrack was not, in 450 frames).
 * What those locks guard is GLib's and GStreamer's own memory, which TSan
 * does not see anyway.  The other direction, a race that only a GLib lock
 * happens to order, is then reported: our code should not rely on one.
 *
 * Built into the test only when -Db_sanitize=thread. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <link.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>

void __tsan_acquire(void *addr);
void __tsan_release(void *addr);

/* GLib's function of that name, looked up once; any thread may be first. */
static void *
real(void **slot, const char *name)
{
    void *f = __atomic_load_n(slot, __ATOMIC_ACQUIRE);

    if (!f) {
        f = dlsym(RTLD_NEXT, name);
        if (!f) {
            fprintf(stderr, "tsan-glib: no %s after this program\n", name);
            abort();
        }
        __atomic_store_n(slot, f, __ATOMIC_RELEASE);
    }
    return f;
}

/* The addresses of libgstlibtrack.so's segments, once it is loaded (the
 * registry loads it before any of its code runs; GStreamer never unloads a
 * plugin). */
static uintptr_t plugin_lo, plugin_hi;

static int
find_plugin(struct dl_phdr_info *info, size_t size, void *data)
{
    uintptr_t lo = UINTPTR_MAX, hi = 0;

    (void)size;
    (void)data;
    if (!info->dlpi_name || !strstr(info->dlpi_name, "/libgstlibtrack.so"))
        return 0;
    for (int i = 0; i < info->dlpi_phnum; i++) {
        const ElfW(Phdr) *ph = &info->dlpi_phdr[i];

        if (ph->p_type != PT_LOAD)
            continue;
        if (info->dlpi_addr + ph->p_vaddr < lo)
            lo = info->dlpi_addr + ph->p_vaddr;
        if (info->dlpi_addr + ph->p_vaddr + ph->p_memsz > hi)
            hi = info->dlpi_addr + ph->p_vaddr + ph->p_memsz;
    }
    __atomic_store_n(&plugin_lo, lo, __ATOMIC_RELAXED);
    __atomic_store_n(&plugin_hi, hi, __ATOMIC_RELEASE);
    return 1;
}

static bool
from_plugin(const void *caller)
{
    uintptr_t hi = __atomic_load_n(&plugin_hi, __ATOMIC_ACQUIRE);

    if (!hi) {
        dl_iterate_phdr(find_plugin, NULL);
        hi = __atomic_load_n(&plugin_hi, __ATOMIC_ACQUIRE);
    }
    return (uintptr_t)caller >= __atomic_load_n(&plugin_lo, __ATOMIC_RELAXED) &&
           (uintptr_t)caller < hi;
}

typedef void (*mutex_fn)(GMutex *);
typedef gboolean (*trylock_fn)(GMutex *);
typedef void (*wait_fn)(GCond *, GMutex *);
typedef gboolean (*wait_until_fn)(GCond *, GMutex *, gint64);

#define REAL(type, name)                                                    \
    static void *name##_slot;                                               \
    type name##_real = (type)real(&name##_slot, #name)

void
g_mutex_lock(GMutex *mutex)
{
    REAL(mutex_fn, g_mutex_lock);

    g_mutex_lock_real(mutex);
    if (from_plugin(__builtin_return_address(0)))
        __tsan_acquire(mutex);
}

gboolean
g_mutex_trylock(GMutex *mutex)
{
    REAL(trylock_fn, g_mutex_trylock);
    gboolean locked = g_mutex_trylock_real(mutex);

    if (locked && from_plugin(__builtin_return_address(0)))
        __tsan_acquire(mutex);
    return locked;
}

void
g_mutex_unlock(GMutex *mutex)
{
    REAL(mutex_fn, g_mutex_unlock);

    if (from_plugin(__builtin_return_address(0)))
        __tsan_release(mutex);
    g_mutex_unlock_real(mutex);
}

void
g_cond_wait(GCond *cond, GMutex *mutex)
{
    REAL(wait_fn, g_cond_wait);
    bool ours = from_plugin(__builtin_return_address(0));

    if (ours)
        __tsan_release(mutex);
    g_cond_wait_real(cond, mutex);
    if (ours)
        __tsan_acquire(mutex);
}

gboolean
g_cond_wait_until(GCond *cond, GMutex *mutex, gint64 end_time)
{
    REAL(wait_until_fn, g_cond_wait_until);
    bool ours = from_plugin(__builtin_return_address(0));
    gboolean signalled;

    if (ours)
        __tsan_release(mutex);
    signalled = g_cond_wait_until_real(cond, mutex, end_time);
    if (ours)
        __tsan_acquire(mutex);
    return signalled;
}

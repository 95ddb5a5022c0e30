/* A user of libtrack outside its tree: tracks one patch over two frames. */
#include <stdio.h>
#include <string.h>

#include <libtrack/libtrack.h>

int
main(void)
{
    static uint8_t a[120][160], b[120][160];
    lt_tracker_config cfg;
    lt_tracker *tr;
    lt_image img;
    lt_track t;
    int id;

    for (int y = 0; y < 120; y++)
        for (int x = 0; x < 160; x++)
            a[y][x] = (uint8_t)((x * 37 + y * 91 + (x * y) % 13) & 0xff);
    /* The second frame is the first moved 3 right and 2 down. */
    for (int y = 0; y < 120; y++)
        for (int x = 0; x < 160; x++)
            b[y][x] = a[y >= 2 ? y - 2 : 0][x >= 3 ? x - 3 : 0];

    lt_tracker_config_init(&cfg, 160, 120);
    if (lt_tracker_new(&cfg, &tr) < 0)
        return 1;
    lt_image_init(&img, &a[0][0], 160, 160, 120, LT_FORMAT_GRAY8);
    id = lt_tracker_add(tr, &img, 80, 60);
    lt_image_init(&img, &b[0][0], 160, 160, 120, LT_FORMAT_GRAY8);
    lt_tracker_update(tr, &img);
    if (lt_tracker_lookup(tr, id, &t) < 0)
        return 1;
    printf("libtrack %s: target %d moved to (%d,%d)\n", lt_version(), id, t.x,
           t.y);
    lt_tracker_free(tr);
    return t.x == 83 && t.y == 62 ? 0 : 1;
}

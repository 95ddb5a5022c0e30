/* What the reliability tests read of their own process from /proc. */
#ifndef LT_PROCSTAT_H
#define LT_PROCSTAT_H

/* Resident memory (VmRSS) in kB, or -1 if unknown. */
long rss_kb(void);

/* Open file descriptors, or -1 if unknown. */
int fd_count(void);

#endif

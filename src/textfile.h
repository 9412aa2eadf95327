/* textfile.h — the text files of a sweep directory (sweep.c, sweep_scripts.c): a growing text,
 * a whole file read, and a file written whole or not at all. Local (one process), no MPI.
 */
#ifndef MPC_TEXTFILE_H
#define MPC_TEXTFILE_H

#include <stddef.h>

/* A growing text; {0} is empty (s stays NULL until the first text_add). */
typedef struct {
    char *s;
    size_t len, cap;
} mpc_text;

/* Appends printf-formatted text (s stays NUL-terminated). */
void text_add(mpc_text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The whole file (NUL-terminated, to be freed; *len its length if len), or NULL with errno set:
 * EISDIR, or EINVAL for a device or pipe, checked before the open (opening a FIFO would wait for
 * a writer), which is no sweep file or scene either. */
char *text_read(const char *path, size_t *len);

/* text_read's errno in words. */
const char *text_read_error(int err);

/* Writes path through path.tmp and a rename: a script that a runner is executing when the sweep is
 * written again keeps its old text (bash reads a script as it goes; a rewrite in place would feed
 * it the new file from the old offset), and a crash leaves the old file or the new one. Mode 0755
 * when executable. 0, or -1 with one line in err. */
int text_write(const char *path, const char *data, size_t len, int executable, char *err, size_t errlen);

#endif

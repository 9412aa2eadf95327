/* textfile.c — see textfile.h. */
#include "textfile.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "error.h"
#include "memory.h"

void text_add(mpc_text *t, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        size_t room = t->cap - t->len;
        int n = vsnprintf(t->s ? t->s + t->len : NULL, t->s ? room : 0, fmt, ap);
        va_end(ap);
        if (n < 0)
            MPC_DIE("vsnprintf failed");
        if (t->s && (size_t)n < room) {
            t->len += (size_t)n;
            return;
        }
        t->cap = 2 * (t->len + (size_t)n + 64);
        t->s = mpc_realloc(t->s, t->cap);
    }
}

const char *text_read_error(int err) { return err == EINVAL ? "not a regular file" : strerror(err); }

char *text_read(const char *path, size_t *len)
{
    /* checked before the open: opening a FIFO would wait for a writer */
    struct stat st;
    int bad = stat(path, &st) ? errno : S_ISDIR(st.st_mode) ? EISDIR : S_ISREG(st.st_mode) ? 0 : EINVAL;
    if (bad) {
        errno = bad;
        return NULL;
    }
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    mpc_text t = {0};
    text_add(&t, "%s", "");
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) {
        if (t.len + n + 1 > t.cap) {
            t.cap = 2 * (t.len + n + 1);
            t.s = mpc_realloc(t.s, t.cap);
        }
        memcpy(t.s + t.len, buf, n);
        t.len += n;
        t.s[t.len] = '\0';
    }
    bad = ferror(f);
    fclose(f);
    if (bad) {
        free(t.s);
        errno = EIO;
        return NULL;
    }
    if (len)
        *len = t.len;
    return t.s;
}

int text_write(const char *path, const char *data, size_t len, int executable, char *err, size_t errlen)
{
    char tmp[4200];
    if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp) {
        snprintf(err, errlen, "%s: path too long", path);
        return -1;
    }
    FILE *f = fopen(tmp, "wb");
    int bad = !f;
    if (f) {
        bad = fwrite(data, 1, len, f) != len;
        bad |= fclose(f) != 0;
    }
    if (bad) {
        snprintf(err, errlen, "cannot write %s: %s; check that the directory is writable", tmp,
                 strerror(errno));
        if (f)
            remove(tmp);
        return -1;
    }
    if (executable && chmod(tmp, 0755)) {
        snprintf(err, errlen, "cannot make %s executable: %s", tmp, strerror(errno));
        remove(tmp);
        return -1;
    }
    if (rename(tmp, path)) {
        snprintf(err, errlen, "cannot rename %s to %s: %s", tmp, path, strerror(errno));
        remove(tmp);
        return -1;
    }
    return 0;
}

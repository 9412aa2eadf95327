/* h5io.h — the HDF5 helpers shared by the output (h5md.c), the fields (fields.c) and the checkpoints.
 *
 * Writers record the first HDF5 failure of the process (the file, the object, the call, errno,
 * and whether the disk is full) and go on, so that every rank still makes the same collective
 * calls; the driver asks h5io_failed() at its collective points (the checkpoint commit, the stop
 * check, the end of the run) and stops every rank with one line (ckpt_fault_exit). A serial series
 * append does nothing once a failure is recorded. HDF5's own diagnostics are silenced at start
 * (main.c), so these messages are the only ones. Readers return an error code instead, quietly,
 * because a checkpoint may be truncated or foreign and its reader words the message.
 *
 * In a file opened with the MPI-IO driver, every call that creates, resizes or writes an object is
 * collective: every rank makes it with the same names and shapes; only the block differs. No MPI
 * here: the callers reduce what may fail on some ranks only (H5IO_READ).
 */
#ifndef MPC_H5IO_H
#define MPC_H5IO_H

#include <hdf5.h>
#include <stddef.h>

#define H5IO_MAX_RANK 3 /* dataset rank of the blocks and series: a row of at most 2 dimensions */

/* Reader results. */
enum { H5IO_MISSING = -1, H5IO_SHAPE = -2, H5IO_READ = -3 };

/* Returns rc; if rc < 0 records the failure (the first one only) with the file and object of loc,
 * the call and errno. */
hid_t h5io_check_at(hid_t rc, hid_t loc, const char *object, const char *call, const char *file,
                    int line);
#define H5IO_CHECK(loc, call) h5io_check_at((call), (loc), NULL, #call, __FILE__, __LINE__)
/* Local. Whether a failure was recorded; h5io_fault: 0 none, 1 a failure, 2 the disk was full,
 * with the file and a description (object: call at source:line: errno text). */
int h5io_failed(void);
int h5io_fault(char *file, size_t flen, char *what, size_t wlen);

/* Scalar attributes of loc (a file, group or dataset); strings fixed-length, NUL-terminated. */
void h5io_attr_int(hid_t loc, const char *name, int value);
void h5io_attr_llong(hid_t loc, const char *name, long long value);
void h5io_attr_double(hid_t loc, const char *name, double value);
void h5io_attr_string(hid_t loc, const char *name, const char *value);
/* A boolean as the enum {FALSE = 0, TRUE = 1} of an 8-bit integer (h5py reads it as a bool). */
void h5io_attr_bool(hid_t loc, const char *name, int value);
/* An object reference to target (a path in loc's file). */
void h5io_attr_reference(hid_t loc, const char *name, const char *target);
/* A variable-length ASCII string (what the H5MD units module asks of unit and system). */
void h5io_attr_vlstring(hid_t loc, const char *name, const char *value);
/* One-dimensional attributes of n values; the strings take the length of the longest. */
void h5io_attr_int_array(hid_t loc, const char *name, int n, const int *values);
void h5io_attr_string_array(hid_t loc, const char *name, int n, const char *const *values);
/* Local: opens a file to read with HDF5's messages off, or returns -1 with errno set: ENOENT,
 * EISDIR, EINVAL for anything not a regular file (a FIFO would block the open), or EIO for a file
 * that HDF5 cannot open. */
hid_t h5io_open_read(const char *path);
/* 0, H5IO_MISSING or H5IO_READ. The string comes back in *value (free it), NULL on failure. */
int h5io_read_attr_llong(hid_t loc, const char *name, long long *value);
int h5io_read_attr_double(hid_t loc, const char *name, double *value);
int h5io_read_attr_string(hid_t loc, const char *name, char **value);

/* Group name of loc, created if it does not exist. Close it. */
hid_t h5io_group(hid_t loc, const char *name);
/* Serial. A scalar string dataset. */
void h5io_dataset_string(hid_t loc, const char *name, const char *value);
/* Serial. Dataset name [dims] (rank nd), written whole from buf; returned open (close it). */
hid_t h5io_dataset(hid_t loc, const char *name, hid_t type, int nd, const hsize_t *dims,
                   const void *buf);

/* Collective in a parallel file (metadata only). Dataset name [d1][d2], a virtual view of row `row`
 * of the dataset source [...][d1][d2] in the same file (type float): a plain dataset for readers
 * that take no hyperslab (the XDMF readers). */
void h5io_virtual_row(hid_t loc, const char *name, const char *source, hsize_t d1, hsize_t d2,
                      hsize_t row);
/* Removes link name of loc if it exists. */
void h5io_unlink(hid_t loc, const char *name);

/* Series: a chunked dataset [rows][inner...] whose first dimension grows by one row per append.
 * create: ninner <= 2 inner dimensions, zero rows; chunk_rows rows per chunk, or 0 for about a
 * thousand elements per chunk (one row per chunk for rows of 4096 elements or more). */
hid_t h5io_series_create(hid_t loc, const char *name, hid_t type, int ninner, const hsize_t *inner,
                         hsize_t chunk_rows);
/* Opens series name and cuts it back to at most keep rows, the count it then has going to *rows
 * (if not NULL); a cut flushes the file. Dies if the series is missing. */
hid_t h5io_series_reopen(hid_t loc, const char *name, hsize_t keep, hsize_t *rows);
/* Serial: writes buf (one whole row) as row `row`, growing the series to row + 1 rows. */
void h5io_series_append(hid_t d, hid_t type, hsize_t row, const void *buf);
/* Collective, in a parallel file: grows the series to row + 1 rows; a rank with mine set writes its
 * block of row `row` from buf, start/count being the inner dimensions (both NULL: the whole row);
 * the other ranks select nothing. */
void h5io_series_append_all(hid_t d, hid_t type, hsize_t row, int mine, const hsize_t *start,
                            const hsize_t *count, const void *buf);

/* Collective blocks of a fixed-shape dataset of rank nd (at most H5IO_MAX_RANK for the reader):
 * this rank's part is the hyperslab start/count, or nothing when count is NULL or has a zero.
 * write: creates dataset name [dims] and writes this rank's part from buf.
 * read: checks that dataset name has exactly the shape dims, then reads this rank's part into buf
 * (independently: every rank must still call it). Returns 0, H5IO_MISSING, H5IO_SHAPE (the same
 * on every rank) or H5IO_READ (possibly on some ranks only). */
void h5io_write_block(hid_t loc, const char *name, hid_t type, int nd, const hsize_t *dims,
                      const hsize_t *start, const hsize_t *count, const void *buf);
int h5io_read_block(hid_t loc, const char *name, hid_t type, int nd, const hsize_t *dims,
                    const hsize_t *start, const hsize_t *count, void *buf);
/* The length of the one-dimensional dataset name into *n: 0, H5IO_MISSING or H5IO_SHAPE. */
int h5io_dataset_length(hid_t loc, const char *name, hsize_t *n);

/* A file named after the output: its name without a trailing ".h5", then suffix
 * ("run.h5" + ".fields.h5" -> "run.fields.h5", "run" + ".ckpt.h5" -> "run.ckpt.h5"). */
void h5io_sibling(const char *output, const char *suffix, char *buf, size_t len);
/* The file name of path without its directory ("dir/run.h5" -> "run.h5"). */
const char *h5io_base_name(const char *path);
/* The directory of path into buf ("dir/run.h5" -> "dir", "/run.h5" -> "/", "run.h5" -> "."). */
void h5io_directory(const char *path, char *buf, size_t len);
/* Puts the written and closed file tmp in path's place (rename), on the disk first and the rename
 * after it (fsync of the file, then of the directory, where the file system allows it): a node
 * that crashes just after must not leave an empty file in the last good one's place. 0, or -1
 * with errno from the rename. */
int h5io_replace(const char *tmp, const char *path);

#endif

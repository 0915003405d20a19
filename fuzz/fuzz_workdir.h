/* fuzz_workdir.h — the scratch folder of a fuzz target: portnet-fuzz.PID under $TMPDIR
 * (/dev/shm if it exists, else /tmp), holding copies of the .pn files of netlists/ (or of
 * $PORTNET_NETLISTS) so that an input that includes "rwa_module.pn" reaches the real modules.
 * libFuzzer's fork-mode workers end with _Exit, so atexit is not enough: each process also
 * removes the folders of processes that no longer exist. Exits the process on failure (this
 * is the harness, at start-up, not portnet). */
#ifndef PORTNET_FUZZ_WORKDIR_H
#define PORTNET_FUZZ_WORKDIR_H

/* Creates the folder and fills it; returns its absolute path (static storage). */
const char *fuzz_workdir_init(void);
/* Empties the folder and copies the netlists in again: whatever an input wrote, or
 * overwrote, is gone before the next one. */
void fuzz_workdir_reset(void);

#endif

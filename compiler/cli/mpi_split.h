/* mpi_split.h — parameter studies split across MPI ranks (`make MPI=1`, then
 * `mpirun -n N portnet sweep ...`; README "Running on a cluster", docs/DESIGN.md).
 *
 * A study is a sequence of items whose rows are written in item order: the --vary steps of
 * sweep and modes (and, by the same calls, the Monte Carlo and worst-case runs of issue 13).
 * mpi_split_range gives each rank one contiguous block of the items, in rank order. Each rank
 * writes its items' rows to a FILE of its own: rank 0 to the output (header first, as the
 * one-process run), every other rank to mpi_split_sink's scratch file; mpi_split_join then
 * appends on rank 0 the other ranks' text in rank order, so that a successful run writes the
 * bytes the one-process run writes, and returns the largest exit status of all ranks, on all
 * ranks (rank 0 then commits its output, or aborts it).
 *
 * Only rank 0 writes: every other rank's standard output goes to /dev/null and its standard
 * error to a scratch file, which mpi_split_join forwards to rank 0's standard error after
 * rank 0's own messages, rank by rank (what a rank said before the study, every rank also
 * said, having read the same input: it is dropped). A command that does not split runs on
 * rank 0 alone (mpi_split_alone). On a failure each rank stops at its own first failing item,
 * so a failing run may report more than the one-process run's first failure.
 *
 * Without MPI (the default build) these are the trivial one-process versions, inline below:
 * mpi_split.c is compiled only with MPI=1 (PORTNET_MPI defined). */
#ifndef PORTNET_MPI_SPLIT_H
#define PORTNET_MPI_SPLIT_H

#include <stdio.h>

#ifdef PORTNET_MPI
/* MPI_Init, and the other ranks' standard streams as above. Call first in main. */
void mpi_split_init(int *argc, char ***argv);
/* MPI_Finalize; returns status. Call last in main. */
int mpi_split_finish(int status);
int mpi_split_rank(void);
int mpi_split_size(void);
/* Items lo .. hi-1 of n for this rank: blocks in rank order, the first n % size ranks one
 * item more, so rank 0 has an item whenever there is one (possibly none: lo == hi). */
void mpi_split_range(int n, int *lo, int *hi);
/* For a rank other than 0: a scratch file for its rows (NULL after a message, errno set).
 * Rank 0 writes to its output and does not call it. */
FILE *mpi_split_sink(void);
/* Collective: every rank calls it once per study, with its FILE (NULL: no rows, e.g. the
 * output failed to open) and its exit status so far. See above. */
int mpi_split_join(FILE *fp, int status);
#else
static inline void mpi_split_init(int *argc, char ***argv)
{
	(void)argc, (void)argv;
}
static inline int mpi_split_finish(int status)
{
	return status;
}
static inline int mpi_split_rank(void)
{
	return 0;
}
static inline int mpi_split_size(void)
{
	return 1;
}
static inline void mpi_split_range(int n, int *lo, int *hi)
{
	*lo = 0;
	*hi = n;
}
static inline FILE *mpi_split_sink(void)
{
	return NULL;
}
static inline int mpi_split_join(FILE *fp, int status)
{
	(void)fp;
	return status;
}
#endif

/* 1 on every rank but 0 when there is more than one: a command that does not split returns
 * at once there, so that it runs (and writes its files) once. */
static inline int mpi_split_alone(void)
{
	return mpi_split_rank() != 0;
}

#endif

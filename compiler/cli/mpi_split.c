/* mpi_split.c — see mpi_split.h. Compiled only with MPI=1 (the Makefile leaves it out
 * otherwise; the guard below keeps a stray build of it empty).
 *
 * The join: every rank but 0 sends, in order, its status, then its rows and its standard
 * error as a length (8 bytes) and pieces of at most PIECE bytes, read back from its scratch
 * files; rank 0 receives rank 1's all, then rank 2's, and so on. A rank that has finished
 * waits in its send until rank 0 reaches it, which costs nothing (its work is done), and no
 * rank holds more than a piece in memory. */
#ifdef PORTNET_MPI
#include "mpi_split.h"

#include <errno.h>
#include <fcntl.h>
#include <mpi.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "arena.h"
#include "outfile.h"

enum { PIECE = 1 << 20, TAG_STATUS = 1, TAG_LENGTH = 2, TAG_TEXT = 3 };

static int rank, size;
static FILE *err_scratch;   /* rank > 0: what became its standard error */
static off_t err_from;      /* where the study's messages begin in it (mpi_split_range) */

void mpi_split_init(int *argc, char ***argv)
{
	if (MPI_Init(argc, argv) != MPI_SUCCESS)
		die("MPI_Init failed");
	MPI_Comm_rank(MPI_COMM_WORLD, &rank);
	MPI_Comm_size(MPI_COMM_WORLD, &size);
	if (rank == 0)
		return;
	int null = open("/dev/null", O_WRONLY | O_CLOEXEC);
	err_scratch = outfile_scratch();
	fflush(stdout);
	fflush(stderr);
	if (null < 0 || !err_scratch || dup2(null, STDOUT_FILENO) < 0 || dup2(fileno(err_scratch), STDERR_FILENO) < 0)
		die("rank %d: cannot redirect its standard streams", rank);
	close(null);
	setvbuf(stderr, NULL, _IONBF, 0);
}

int mpi_split_finish(int status)
{
	fflush(stdout);
	MPI_Finalize();
	return status;
}

int mpi_split_rank(void)
{
	return rank;
}

int mpi_split_size(void)
{
	return size;
}

void mpi_split_range(int n, int *lo, int *hi)
{
	if (err_scratch) {   /* what the rank said before: rank 0 said it too */
		fflush(stderr);
		err_from = lseek(fileno(err_scratch), 0, SEEK_END);
	}
	int share = n / size, extra = n % size;   /* the first n % size ranks take one more */
	*lo = rank * share + (rank < extra ? rank : extra);
	*hi = *lo + share + (rank < extra);
}

FILE *mpi_split_sink(void)
{
	FILE *fp = outfile_scratch();
	if (!fp)
		fprintf(stderr, "portnet: error: rank %d: cannot make a scratch file: %s\n", rank, strerror(errno));
	return fp;
}

/* ---- the join ------------------------------------------------------------------------------ */

/* fd's text from offset from to its end, to rank 0. */
static void send_text(int fd, off_t from)
{
	off_t end = fd >= 0 ? lseek(fd, 0, SEEK_END) : from;
	uint64_t length = end > from ? (uint64_t)(end - from) : 0;
	MPI_Send(&length, 8, MPI_BYTE, 0, TAG_LENGTH, MPI_COMM_WORLD);
	char *piece = length ? malloc(PIECE) : NULL;
	if (length && !piece)
		die("out of memory");
	for (uint64_t done = 0; done < length;) {
		size_t n = length - done < PIECE ? (size_t)(length - done) : PIECE;
		ssize_t got = pread(fd, piece, n, from + (off_t)done);
		if (got != (ssize_t)n)
			die("rank %d: reading back its scratch file failed", rank);
		MPI_Send(piece, (int)n, MPI_BYTE, 0, TAG_TEXT, MPI_COMM_WORLD);
		done += n;
	}
	free(piece);
}

/* Rank from's next text, appended to fp (dropped when fp is NULL). */
static void receive_text(int from, FILE *fp)
{
	uint64_t length;
	MPI_Recv(&length, 8, MPI_BYTE, from, TAG_LENGTH, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
	char *piece = length ? malloc(PIECE) : NULL;
	if (length && !piece)
		die("out of memory");
	for (uint64_t done = 0; done < length;) {
		size_t n = length - done < PIECE ? (size_t)(length - done) : PIECE;
		MPI_Recv(piece, (int)n, MPI_BYTE, from, TAG_TEXT, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
		if (fp)
			fwrite(piece, 1, n, fp);
		done += n;
	}
	free(piece);
}

int mpi_split_join(FILE *fp, int status)
{
	if (rank == 0) {
		fflush(stderr);   /* rank 0's own messages first */
		for (int r = 1; r < size; r++) {
			int theirs;
			MPI_Recv(&theirs, 1, MPI_INT, r, TAG_STATUS, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
			status = theirs > status ? theirs : status;
			receive_text(r, fp);
			receive_text(r, stderr);
		}
		fflush(stderr);
	} else {
		int failed = fp && (fflush(fp) || ferror(fp));
		if (failed) {
			fprintf(stderr, "portnet: error: rank %d: writing its scratch file failed\n", rank);
			status = status ? status : 1;
		}
		MPI_Send(&status, 1, MPI_INT, 0, TAG_STATUS, MPI_COMM_WORLD);
		send_text(fp ? fileno(fp) : -1, 0);
		fflush(stderr);
		send_text(fileno(err_scratch), err_from);
	}
	MPI_Allreduce(MPI_IN_PLACE, &status, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
	return status;
}
#endif

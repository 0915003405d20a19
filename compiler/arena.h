/* arena.h — bump allocator for compiler objects: everything is freed at once at the end (of
 * the run, or of one --vary step for a scratch arena). arena_alloc never returns NULL: running
 * out of memory is fatal (die), because a compiler that cannot allocate a few kilobytes of
 * AST cannot report anything useful either. */
#ifndef PORTNET_ARENA_H
#define PORTNET_ARENA_H

#include <stddef.h>

typedef struct ArenaChunk ArenaChunk;
typedef struct {
	ArenaChunk *head;
} Arena;

void arena_init(Arena *arena);
/* Frees every chunk; the arena is then empty and may be used again (a scratch arena for
 * one --vary step is freed after the step and reused for the next). */
void arena_free(Arena *arena);
/* Zeroed, aligned for any type. */
void *arena_alloc(Arena *arena, size_t size);
char *arena_strdup(Arena *arena, const char *s);
char *arena_strndup(Arena *arena, const char *s, size_t n);
/* printf into the arena. */
char *arena_printf(Arena *arena, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Internal bugs only: prints file:line and the message, then aborts. */
#define die(...) die_at(__FILE__, __LINE__, __VA_ARGS__)
_Noreturn void die_at(const char *file, int line, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

#endif

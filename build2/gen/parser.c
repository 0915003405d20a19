/* A Bison parser, made by GNU Bison 3.8.2.  */

/* Bison implementation for Yacc-like parsers in C

   Copyright (C) 1984, 1989-1990, 2000-2015, 2018-2021 Free Software Foundation,
   Inc.

   This program is free software: you can redistribute it and/or modify
   it under the terms of the GNU General Public License as published by
   the Free Software Foundation, either version 3 of the License, or
   (at your option) any later version.

   This program is distributed in the hope that it will be useful,
   but WITHOUT ANY WARRANTY; without even the implied warranty of
   MERCHANTABILITY or FITNESS FOR A PARTICULAR PURPOSE.  See the
   GNU General Public License for more details.

   You should have received a copy of the GNU General Public License
   along with this program.  If not, see <https://www.gnu.org/licenses/>.  */

/* As a special exception, you may create a larger work that contains
   part or all of the Bison parser skeleton and distribute that work
   under terms of your choice, so long as that work isn't itself a
   parser generator using the skeleton or a modified version thereof
   as a parser skeleton.  Alternatively, if you modify or redistribute
   the parser skeleton itself, you may (at your option) remove this
   special exception, which will cause the skeleton and the resulting
   Bison output files to be licensed under the GNU General Public
   License without this special exception.

   This special exception was added by the Free Software Foundation in
   version 2.2 of Bison.  */

/* C LALR(1) parser skeleton written by Richard Stallman, by
   simplifying the original so-called "semantic" parser.  */

/* DO NOT RELY ON FEATURES THAT ARE NOT DOCUMENTED in the manual,
   especially those whose name start with YY_ or yy_.  They are
   private implementation details that can be changed or removed.  */

/* All symbols defined below should begin with yy or YY, to avoid
   infringing on user name space.  This should be done even for local
   variables, as they might otherwise be expanded by user macros.
   There are some unavoidable exceptions within include files to
   define necessary library symbols; they are noted "INFRINGES ON
   USER NAME SPACE" below.  */

/* Identify Bison output, and Bison version.  */
#define YYBISON 30802

/* Bison version string.  */
#define YYBISON_VERSION "3.8.2"

/* Skeleton name.  */
#define YYSKELETON_NAME "yacc.c"

/* Pure parsers.  */
#define YYPURE 2

/* Push parsers.  */
#define YYPUSH 0

/* Pull parsers.  */
#define YYPULL 1





# ifndef YY_CAST
#  ifdef __cplusplus
#   define YY_CAST(Type, Val) static_cast<Type> (Val)
#   define YY_REINTERPRET_CAST(Type, Val) reinterpret_cast<Type> (Val)
#  else
#   define YY_CAST(Type, Val) ((Type) (Val))
#   define YY_REINTERPRET_CAST(Type, Val) ((Type) (Val))
#  endif
# endif
# ifndef YY_NULLPTR
#  if defined __cplusplus
#   if 201103L <= __cplusplus
#    define YY_NULLPTR nullptr
#   else
#    define YY_NULLPTR 0
#   endif
#  else
#   define YY_NULLPTR ((void*)0)
#  endif
# endif

#include "parser.h"
/* Symbol kind.  */
enum yysymbol_kind_t
{
  YYSYMBOL_YYEMPTY = -2,
  YYSYMBOL_YYEOF = 0,                      /* "end of file"  */
  YYSYMBOL_YYerror = 1,                    /* error  */
  YYSYMBOL_YYUNDEF = 2,                    /* "invalid token"  */
  YYSYMBOL_START_EXPR = 3,                 /* "start of expression"  */
  YYSYMBOL_IDENT = 4,                      /* "name"  */
  YYSYMBOL_NUMBER = 5,                     /* "number"  */
  YYSYMBOL_STRING = 6,                     /* "string"  */
  YYSYMBOL_UNIT = 7,                       /* "unit"  */
  YYSYMBOL_PARAM = 8,                      /* "param"  */
  YYSYMBOL_INCLUDE = 9,                    /* "include"  */
  YYSYMBOL_MODULE = 10,                    /* "module"  */
  YYSYMBOL_INSTANCE = 11,                  /* "instance"  */
  YYSYMBOL_CONNECT = 12,                   /* "connect"  */
  YYSYMBOL_CLAMP = 13,                     /* "clamp"  */
  YYSYMBOL_MOTOR = 14,                     /* "motor"  */
  YYSYMBOL_PORT = 15,                      /* "port"  */
  YYSYMBOL_INPUT = 16,                     /* "input"  */
  YYSYMBOL_OUTPUT = 17,                    /* "output"  */
  YYSYMBOL_ANALYSIS = 18,                  /* "analysis"  */
  YYSYMBOL_FRAME = 19,                     /* "frame"  */
  YYSYMBOL_AT = 20,                        /* "at"  */
  YYSYMBOL_ROTATE = 21,                    /* "rotate"  */
  YYSYMBOL_MATE = 22,                      /* "mate"  */
  YYSYMBOL_ON = 23,                        /* "on"  */
  YYSYMBOL_WIRE = 24,                      /* "wire"  */
  YYSYMBOL_FREE = 25,                      /* "free"  */
  YYSYMBOL_FOR = 26,                       /* "for"  */
  YYSYMBOL_UNCERTAIN = 27,                 /* "uncertain"  */
  YYSYMBOL_VARYING = 28,                   /* "varying"  */
  YYSYMBOL_DASHDASH = 29,                  /* "--"  */
  YYSYMBOL_ARROW = 30,                     /* "->"  */
  YYSYMBOL_31_ = 31,                       /* '}'  */
  YYSYMBOL_32_ = 32,                       /* '='  */
  YYSYMBOL_33_ = 33,                       /* ';'  */
  YYSYMBOL_34_ = 34,                       /* '%'  */
  YYSYMBOL_35_ = 35,                       /* '{'  */
  YYSYMBOL_36_ = 36,                       /* '('  */
  YYSYMBOL_37_ = 37,                       /* ')'  */
  YYSYMBOL_38_ = 38,                       /* ':'  */
  YYSYMBOL_39_ = 39,                       /* ','  */
  YYSYMBOL_40_ = 40,                       /* '['  */
  YYSYMBOL_41_ = 41,                       /* ']'  */
  YYSYMBOL_42_ = 42,                       /* '+'  */
  YYSYMBOL_43_ = 43,                       /* '-'  */
  YYSYMBOL_44_ = 44,                       /* '*'  */
  YYSYMBOL_45_ = 45,                       /* '/'  */
  YYSYMBOL_46_ = 46,                       /* '^'  */
  YYSYMBOL_47_ = 47,                       /* '.'  */
  YYSYMBOL_YYACCEPT = 48,                  /* $accept  */
  YYSYMBOL_start = 49,                     /* start  */
  YYSYMBOL_file = 50,                      /* file  */
  YYSYMBOL_stmt = 51,                      /* stmt  */
  YYSYMBOL_52_1 = 52,                      /* $@1  */
  YYSYMBOL_53_2 = 53,                      /* $@2  */
  YYSYMBOL_54_3 = 54,                      /* $@3  */
  YYSYMBOL_55_4 = 55,                      /* $@4  */
  YYSYMBOL_56_5 = 56,                      /* $@5  */
  YYSYMBOL_stmts = 57,                     /* stmts  */
  YYSYMBOL_formals = 58,                   /* formals  */
  YYSYMBOL_formal_list = 59,               /* formal_list  */
  YYSYMBOL_formal = 60,                    /* formal  */
  YYSYMBOL_actuals = 61,                   /* actuals  */
  YYSYMBOL_actual_list = 62,               /* actual_list  */
  YYSYMBOL_actual = 63,                    /* actual  */
  YYSYMBOL_placements = 64,                /* placements  */
  YYSYMBOL_placement = 65,                 /* placement  */
  YYSYMBOL_selection = 66,                 /* selection  */
  YYSYMBOL_items = 67,                     /* items  */
  YYSYMBOL_item = 68,                      /* item  */
  YYSYMBOL_69_6 = 69,                      /* $@6  */
  YYSYMBOL_70_7 = 70,                      /* $@7  */
  YYSYMBOL_fieldname = 71,                 /* fieldname  */
  YYSYMBOL_expr = 72,                      /* expr  */
  YYSYMBOL_sum = 73,                       /* sum  */
  YYSYMBOL_term = 74,                      /* term  */
  YYSYMBOL_unary = 75,                     /* unary  */
  YYSYMBOL_power = 76,                     /* power  */
  YYSYMBOL_postfix = 77,                   /* postfix  */
  YYSYMBOL_primary = 78,                   /* primary  */
  YYSYMBOL_list = 79,                      /* list  */
  YYSYMBOL_rows = 80,                      /* rows  */
  YYSYMBOL_path = 81,                      /* path  */
  YYSYMBOL_index = 82                      /* index  */
};
typedef enum yysymbol_kind_t yysymbol_kind_t;



/* Unqualified %code blocks.  */
#line 12 "grammar/parser.y"

#include <stdio.h>
#include <string.h>

#include "lexer.h"

#define SCANNER (ctx->scanner)

/* Spans run from the first symbol's start to the last one's end; an empty rule sits at
 * the end of the symbol before it. */
#define YYLLOC_DEFAULT(Cur, Rhs, N)                                           \
	do {                                                                      \
		if (N) {                                                              \
			(Cur) = ast_join(YYRHSLOC(Rhs, 1), YYRHSLOC(Rhs, N));             \
		} else {                                                              \
			(Cur) = YYRHSLOC(Rhs, 0);                                         \
			(Cur).first_line = (Cur).last_line;                               \
			(Cur).first_column = (Cur).last_column;                           \
			(Cur).first_offset = (Cur).last_offset;                           \
		}                                                                     \
	} while (0)

static void yyerror(const Span *span, ParseCtx *ctx, const char *msg);

/* An empty statement or item (`;`) also ends error recovery: after it the parser is back
 * in step, and may report the next error at once, unless that ';' was inside brackets
 * (as in a matrix [1, 2; 3, 4]) that the recovery skipped. */
static int in_step(const ParseCtx *ctx)
{
	return ctx->depth <= ctx->n_open;
}

#line 219 "build2/gen/parser.c"

#ifdef short
# undef short
#endif

/* On compilers that do not define __PTRDIFF_MAX__ etc., make sure
   <limits.h> and (if available) <stdint.h> are included
   so that the code can choose integer types of a good width.  */

#ifndef __PTRDIFF_MAX__
# include <limits.h> /* INFRINGES ON USER NAME SPACE */
# if defined __STDC_VERSION__ && 199901 <= __STDC_VERSION__
#  include <stdint.h> /* INFRINGES ON USER NAME SPACE */
#  define YY_STDINT_H
# endif
#endif

/* Narrow types that promote to a signed type and that can represent a
   signed or unsigned integer of at least N bits.  In tables they can
   save space and decrease cache pressure.  Promoting to a signed type
   helps avoid bugs in integer arithmetic.  */

#ifdef __INT_LEAST8_MAX__
typedef __INT_LEAST8_TYPE__ yytype_int8;
#elif defined YY_STDINT_H
typedef int_least8_t yytype_int8;
#else
typedef signed char yytype_int8;
#endif

#ifdef __INT_LEAST16_MAX__
typedef __INT_LEAST16_TYPE__ yytype_int16;
#elif defined YY_STDINT_H
typedef int_least16_t yytype_int16;
#else
typedef short yytype_int16;
#endif

/* Work around bug in HP-UX 11.23, which defines these macros
   incorrectly for preprocessor constants.  This workaround can likely
   be removed in 2023, as HPE has promised support for HP-UX 11.23
   (aka HP-UX 11i v2) only through the end of 2022; see Table 2 of
   <https://h20195.www2.hpe.com/V2/getpdf.aspx/4AA4-7673ENW.pdf>.  */
#ifdef __hpux
# undef UINT_LEAST8_MAX
# undef UINT_LEAST16_MAX
# define UINT_LEAST8_MAX 255
# define UINT_LEAST16_MAX 65535
#endif

#if defined __UINT_LEAST8_MAX__ && __UINT_LEAST8_MAX__ <= __INT_MAX__
typedef __UINT_LEAST8_TYPE__ yytype_uint8;
#elif (!defined __UINT_LEAST8_MAX__ && defined YY_STDINT_H \
       && UINT_LEAST8_MAX <= INT_MAX)
typedef uint_least8_t yytype_uint8;
#elif !defined __UINT_LEAST8_MAX__ && UCHAR_MAX <= INT_MAX
typedef unsigned char yytype_uint8;
#else
typedef short yytype_uint8;
#endif

#if defined __UINT_LEAST16_MAX__ && __UINT_LEAST16_MAX__ <= __INT_MAX__
typedef __UINT_LEAST16_TYPE__ yytype_uint16;
#elif (!defined __UINT_LEAST16_MAX__ && defined YY_STDINT_H \
       && UINT_LEAST16_MAX <= INT_MAX)
typedef uint_least16_t yytype_uint16;
#elif !defined __UINT_LEAST16_MAX__ && USHRT_MAX <= INT_MAX
typedef unsigned short yytype_uint16;
#else
typedef int yytype_uint16;
#endif

#ifndef YYPTRDIFF_T
# if defined __PTRDIFF_TYPE__ && defined __PTRDIFF_MAX__
#  define YYPTRDIFF_T __PTRDIFF_TYPE__
#  define YYPTRDIFF_MAXIMUM __PTRDIFF_MAX__
# elif defined PTRDIFF_MAX
#  ifndef ptrdiff_t
#   include <stddef.h> /* INFRINGES ON USER NAME SPACE */
#  endif
#  define YYPTRDIFF_T ptrdiff_t
#  define YYPTRDIFF_MAXIMUM PTRDIFF_MAX
# else
#  define YYPTRDIFF_T long
#  define YYPTRDIFF_MAXIMUM LONG_MAX
# endif
#endif

#ifndef YYSIZE_T
# ifdef __SIZE_TYPE__
#  define YYSIZE_T __SIZE_TYPE__
# elif defined size_t
#  define YYSIZE_T size_t
# elif defined __STDC_VERSION__ && 199901 <= __STDC_VERSION__
#  include <stddef.h> /* INFRINGES ON USER NAME SPACE */
#  define YYSIZE_T size_t
# else
#  define YYSIZE_T unsigned
# endif
#endif

#define YYSIZE_MAXIMUM                                  \
  YY_CAST (YYPTRDIFF_T,                                 \
           (YYPTRDIFF_MAXIMUM < YY_CAST (YYSIZE_T, -1)  \
            ? YYPTRDIFF_MAXIMUM                         \
            : YY_CAST (YYSIZE_T, -1)))

#define YYSIZEOF(X) YY_CAST (YYPTRDIFF_T, sizeof (X))


/* Stored state numbers (used for stacks). */
typedef yytype_uint8 yy_state_t;

/* State numbers in computations.  */
typedef int yy_state_fast_t;

#ifndef YY_
# if defined YYENABLE_NLS && YYENABLE_NLS
#  if ENABLE_NLS
#   include <libintl.h> /* INFRINGES ON USER NAME SPACE */
#   define YY_(Msgid) dgettext ("bison-runtime", Msgid)
#  endif
# endif
# ifndef YY_
#  define YY_(Msgid) Msgid
# endif
#endif


#ifndef YY_ATTRIBUTE_PURE
# if defined __GNUC__ && 2 < __GNUC__ + (96 <= __GNUC_MINOR__)
#  define YY_ATTRIBUTE_PURE __attribute__ ((__pure__))
# else
#  define YY_ATTRIBUTE_PURE
# endif
#endif

#ifndef YY_ATTRIBUTE_UNUSED
# if defined __GNUC__ && 2 < __GNUC__ + (7 <= __GNUC_MINOR__)
#  define YY_ATTRIBUTE_UNUSED __attribute__ ((__unused__))
# else
#  define YY_ATTRIBUTE_UNUSED
# endif
#endif

/* Suppress unused-variable warnings by "using" E.  */
#if ! defined lint || defined __GNUC__
# define YY_USE(E) ((void) (E))
#else
# define YY_USE(E) /* empty */
#endif

/* Suppress an incorrect diagnostic about yylval being uninitialized.  */
#if defined __GNUC__ && ! defined __ICC && 406 <= __GNUC__ * 100 + __GNUC_MINOR__
# if __GNUC__ * 100 + __GNUC_MINOR__ < 407
#  define YY_IGNORE_MAYBE_UNINITIALIZED_BEGIN                           \
    _Pragma ("GCC diagnostic push")                                     \
    _Pragma ("GCC diagnostic ignored \"-Wuninitialized\"")
# else
#  define YY_IGNORE_MAYBE_UNINITIALIZED_BEGIN                           \
    _Pragma ("GCC diagnostic push")                                     \
    _Pragma ("GCC diagnostic ignored \"-Wuninitialized\"")              \
    _Pragma ("GCC diagnostic ignored \"-Wmaybe-uninitialized\"")
# endif
# define YY_IGNORE_MAYBE_UNINITIALIZED_END      \
    _Pragma ("GCC diagnostic pop")
#else
# define YY_INITIAL_VALUE(Value) Value
#endif
#ifndef YY_IGNORE_MAYBE_UNINITIALIZED_BEGIN
# define YY_IGNORE_MAYBE_UNINITIALIZED_BEGIN
# define YY_IGNORE_MAYBE_UNINITIALIZED_END
#endif
#ifndef YY_INITIAL_VALUE
# define YY_INITIAL_VALUE(Value) /* Nothing. */
#endif

#if defined __cplusplus && defined __GNUC__ && ! defined __ICC && 6 <= __GNUC__
# define YY_IGNORE_USELESS_CAST_BEGIN                          \
    _Pragma ("GCC diagnostic push")                            \
    _Pragma ("GCC diagnostic ignored \"-Wuseless-cast\"")
# define YY_IGNORE_USELESS_CAST_END            \
    _Pragma ("GCC diagnostic pop")
#endif
#ifndef YY_IGNORE_USELESS_CAST_BEGIN
# define YY_IGNORE_USELESS_CAST_BEGIN
# define YY_IGNORE_USELESS_CAST_END
#endif


#define YY_ASSERT(E) ((void) (0 && (E)))

#if 1

/* The parser invokes alloca or malloc; define the necessary symbols.  */

# ifdef YYSTACK_ALLOC
   /* Pacify GCC's 'empty if-body' warning.  */
#  define YYSTACK_FREE(Ptr) do { /* empty */; } while (0)
#  ifndef YYSTACK_ALLOC_MAXIMUM
    /* The OS might guarantee only one guard page at the bottom of the stack,
       and a page size can be as small as 4096 bytes.  So we cannot safely
       invoke alloca (N) if N exceeds 4096.  Use a slightly smaller number
       to allow for a few compiler-allocated temporary stack slots.  */
#   define YYSTACK_ALLOC_MAXIMUM 4032 /* reasonable circa 2006 */
#  endif
# else
#  define YYSTACK_ALLOC YYMALLOC
#  define YYSTACK_FREE YYFREE
#  ifndef YYSTACK_ALLOC_MAXIMUM
#   define YYSTACK_ALLOC_MAXIMUM YYSIZE_MAXIMUM
#  endif
#  if (defined __cplusplus && ! defined EXIT_SUCCESS \
       && ! ((defined YYMALLOC || defined malloc) \
             && (defined YYFREE || defined free)))
#   include <stdlib.h> /* INFRINGES ON USER NAME SPACE */
#   ifndef EXIT_SUCCESS
#    define EXIT_SUCCESS 0
#   endif
#  endif
#  ifndef YYMALLOC
#   define YYMALLOC malloc
#   if ! defined malloc && ! defined EXIT_SUCCESS
void *malloc (YYSIZE_T); /* INFRINGES ON USER NAME SPACE */
#   endif
#  endif
#  ifndef YYFREE
#   define YYFREE free
#   if ! defined free && ! defined EXIT_SUCCESS
void free (void *); /* INFRINGES ON USER NAME SPACE */
#   endif
#  endif
# endif
# define YYCOPY_NEEDED 1
#endif /* 1 */

#if (! defined yyoverflow \
     && (! defined __cplusplus \
         || (defined YYLTYPE_IS_TRIVIAL && YYLTYPE_IS_TRIVIAL \
             && defined YYSTYPE_IS_TRIVIAL && YYSTYPE_IS_TRIVIAL)))

/* A type that is properly aligned for any stack member.  */
union yyalloc
{
  yy_state_t yyss_alloc;
  YYSTYPE yyvs_alloc;
  YYLTYPE yyls_alloc;
};

/* The size of the maximum gap between one aligned stack and the next.  */
# define YYSTACK_GAP_MAXIMUM (YYSIZEOF (union yyalloc) - 1)

/* The size of an array large to enough to hold all stacks, each with
   N elements.  */
# define YYSTACK_BYTES(N) \
     ((N) * (YYSIZEOF (yy_state_t) + YYSIZEOF (YYSTYPE) \
             + YYSIZEOF (YYLTYPE)) \
      + 2 * YYSTACK_GAP_MAXIMUM)

# define YYCOPY_NEEDED 1

/* Relocate STACK from its old location to the new one.  The
   local variables YYSIZE and YYSTACKSIZE give the old and new number of
   elements in the stack, and YYPTR gives the new location of the
   stack.  Advance YYPTR to a properly aligned location for the next
   stack.  */
# define YYSTACK_RELOCATE(Stack_alloc, Stack)                           \
    do                                                                  \
      {                                                                 \
        YYPTRDIFF_T yynewbytes;                                         \
        YYCOPY (&yyptr->Stack_alloc, Stack, yysize);                    \
        Stack = &yyptr->Stack_alloc;                                    \
        yynewbytes = yystacksize * YYSIZEOF (*Stack) + YYSTACK_GAP_MAXIMUM; \
        yyptr += yynewbytes / YYSIZEOF (*yyptr);                        \
      }                                                                 \
    while (0)

#endif

#if defined YYCOPY_NEEDED && YYCOPY_NEEDED
/* Copy COUNT objects from SRC to DST.  The source and destination do
   not overlap.  */
# ifndef YYCOPY
#  if defined __GNUC__ && 1 < __GNUC__
#   define YYCOPY(Dst, Src, Count) \
      __builtin_memcpy (Dst, Src, YY_CAST (YYSIZE_T, (Count)) * sizeof (*(Src)))
#  else
#   define YYCOPY(Dst, Src, Count)              \
      do                                        \
        {                                       \
          YYPTRDIFF_T yyi;                      \
          for (yyi = 0; yyi < (Count); yyi++)   \
            (Dst)[yyi] = (Src)[yyi];            \
        }                                       \
      while (0)
#  endif
# endif
#endif /* !YYCOPY_NEEDED */

/* YYFINAL -- State number of the termination state.  */
#define YYFINAL  20
/* YYLAST -- Last index in YYTABLE.  */
#define YYLAST   319

/* YYNTOKENS -- Number of terminals.  */
#define YYNTOKENS  48
/* YYNNTS -- Number of nonterminals.  */
#define YYNNTS  35
/* YYNRULES -- Number of rules.  */
#define YYNRULES  109
/* YYNSTATES -- Number of states.  */
#define YYNSTATES  239

/* YYMAXUTOK -- Last valid token kind.  */
#define YYMAXUTOK   285


/* YYTRANSLATE(TOKEN-NUM) -- Symbol number corresponding to TOKEN-NUM
   as returned by yylex, with out-of-bounds checking.  */
#define YYTRANSLATE(YYX)                                \
  (0 <= (YYX) && (YYX) <= YYMAXUTOK                     \
   ? YY_CAST (yysymbol_kind_t, yytranslate[YYX])        \
   : YYSYMBOL_YYUNDEF)

/* YYTRANSLATE[TOKEN-NUM] -- Symbol number corresponding to TOKEN-NUM
   as returned by yylex.  */
static const yytype_int8 yytranslate[] =
{
       0,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,    34,     2,     2,
      36,    37,    44,    42,    39,    43,    47,    45,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,    38,    33,
       2,    32,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,    40,     2,    41,    46,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,    35,     2,    31,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     2,     2,     2,     2,
       2,     2,     2,     2,     2,     2,     1,     2,     3,     4,
       5,     6,     7,     8,     9,    10,    11,    12,    13,    14,
      15,    16,    17,    18,    19,    20,    21,    22,    23,    24,
      25,    26,    27,    28,    29,    30
};

#if YYDEBUG
/* YYRLINE[YYN] -- Source line where rule number YYN was defined.  */
static const yytype_int16 yyrline[] =
{
       0,    99,    99,   100,   104,   105,   106,   111,   112,   114,
     116,   118,   119,   119,   121,   121,   123,   123,   125,   125,
     127,   127,   129,   131,   132,   133,   134,   135,   136,   137,
     138,   139,   140,   141,   142,   146,   147,   151,   152,   156,
     157,   161,   162,   166,   167,   171,   172,   176,   177,   181,
     182,   186,   187,   188,   189,   194,   199,   200,   204,   205,
     206,   207,   208,   208,   210,   210,   212,   213,   218,   218,
     218,   218,   218,   218,   218,   223,   224,   225,   229,   230,
     231,   235,   236,   237,   242,   243,   244,   248,   249,   253,
     254,   258,   259,   260,   261,   262,   263,   264,   265,   266,
     270,   271,   275,   276,   281,   282,   283,   284,   288,   289
};
#endif

/** Accessing symbol of state STATE.  */
#define YY_ACCESSING_SYMBOL(State) YY_CAST (yysymbol_kind_t, yystos[State])

#if 1
/* The user-facing name of the symbol whose (internal) number is
   YYSYMBOL.  No bounds checking.  */
static const char *yysymbol_name (yysymbol_kind_t yysymbol) YY_ATTRIBUTE_UNUSED;

static const char *
yysymbol_name (yysymbol_kind_t yysymbol)
{
  static const char *const yy_sname[] =
  {
  "end of file", "error", "invalid token", "start of expression", "name",
  "number", "string", "unit", "param", "include", "module", "instance",
  "connect", "clamp", "motor", "port", "input", "output", "analysis",
  "frame", "at", "rotate", "mate", "on", "wire", "free", "for",
  "uncertain", "varying", "--", "->", "'}'", "'='", "';'", "'%'", "'{'",
  "'('", "')'", "':'", "','", "'['", "']'", "'+'", "'-'", "'*'", "'/'",
  "'^'", "'.'", "$accept", "start", "file", "stmt", "$@1", "$@2", "$@3",
  "$@4", "$@5", "stmts", "formals", "formal_list", "formal", "actuals",
  "actual_list", "actual", "placements", "placement", "selection", "items",
  "item", "$@6", "$@7", "fieldname", "expr", "sum", "term", "unary",
  "power", "postfix", "primary", "list", "rows", "path", "index", YY_NULLPTR
  };
  return yy_sname[yysymbol];
}
#endif

#define YYPACT_NINF (-129)

#define yypact_value_is_default(Yyn) \
  ((Yyn) == YYPACT_NINF)

#define YYTABLE_NINF (-3)

#define yytable_value_is_error(Yyn) \
  0

/* YYPACT[STATE-NUM] -- Index in YYTABLE of the portion describing
   STATE-NUM.  */
static const yytype_int16 yypact[] =
{
      43,    32,    70,   100,    63,  -129,  -129,  -129,    32,    32,
      32,    32,  -129,   141,    91,  -129,  -129,    41,    89,   124,
    -129,   106,   172,   183,   187,   197,   212,   212,   212,   212,
     212,   212,   212,   224,   226,   212,   212,   227,  -129,  -129,
      24,    32,    90,  -129,   195,    36,  -129,  -129,    32,    32,
      32,    32,    32,    32,  -129,   232,  -129,   205,   211,   216,
     208,   217,   -26,   -14,    16,   -15,   -13,    18,    -6,   248,
     223,   230,   124,    26,   257,  -129,   130,   160,   225,  -129,
      32,    32,    32,  -129,   247,    91,    91,  -129,  -129,  -129,
     229,  -129,    32,  -129,   259,   263,   212,   212,  -129,   212,
     212,   212,  -129,   212,   238,  -129,   212,  -129,    32,  -129,
      32,  -129,   149,  -129,   195,    32,    32,  -129,    25,   244,
     240,   243,  -129,   256,    29,    95,    -7,    98,    99,   133,
    -129,  -129,   258,   261,   118,  -129,   118,   252,   158,    32,
      32,  -129,    32,   265,   259,    50,  -129,  -129,   212,  -129,
    -129,  -129,  -129,   222,  -129,  -129,  -129,  -129,     0,   290,
    -129,  -129,  -129,  -129,  -129,  -129,  -129,  -129,   266,   161,
     268,  -129,  -129,  -129,    66,   262,   267,  -129,  -129,   135,
     231,  -129,  -129,   -10,  -129,    65,    32,  -129,   269,  -129,
    -129,    32,  -129,    50,  -129,  -129,   139,    32,  -129,  -129,
      32,   298,   271,  -129,   196,  -129,   101,  -129,  -129,  -129,
    -129,   272,  -129,   255,   274,   270,  -129,  -129,   304,    32,
      32,   305,  -129,  -129,  -129,   264,  -129,  -129,   278,  -129,
    -129,  -129,   289,  -129,    32,   212,   280,   124,  -129
};

/* YYDEFACT[STATE-NUM] -- Default reduction number in state STATE-NUM.
   Performed when YYTABLE does not specify something else to do.  Zero
   means the default is an error.  */
static const yytype_int8 yydefact[] =
{
       4,     0,     0,     0,   104,    91,    92,    93,     0,     0,
       0,     0,     3,    75,    78,    81,    84,    87,    89,    94,
       1,    34,     0,     0,     0,     0,     0,     0,     0,     0,
       0,     0,     0,     0,     0,     0,     0,     0,    33,     5,
       0,     0,     0,   100,   102,     0,    86,    85,     0,     0,
       0,     0,     0,     0,    90,     0,     6,     0,     0,     0,
       0,   104,     0,     0,     0,     0,     0,     0,     0,     0,
       0,     0,    55,     0,     0,    95,     0,   108,     0,    97,
       0,     0,     0,    99,    77,    79,    80,    82,    83,    88,
     106,    12,     0,    11,    37,     0,     0,     0,    26,     0,
       0,     0,    30,     0,     0,    14,     0,    28,     0,    96,
       0,   105,     0,   101,   103,     0,     0,    56,     0,    41,
       0,    38,    39,     0,     0,     0,     0,     0,     0,     0,
      16,    56,     0,     0,   109,    98,    76,     0,     0,     0,
       0,     7,     0,     0,     0,    43,    23,    25,     0,    29,
      31,    32,    56,     0,    24,    20,   107,    67,    68,    73,
      71,    72,    70,    69,    74,    13,    66,    57,     0,     0,
       0,    42,    18,    40,   104,     0,    44,    45,    47,     0,
       0,    15,    35,     0,    62,     0,     0,     9,     0,    10,
      35,     0,    49,     0,    27,    17,     0,     0,    64,    56,
       0,     0,     0,     8,     0,    48,     0,    46,    34,    21,
      36,     0,    56,     0,     0,     0,    58,    19,     0,     0,
       0,     0,    22,    50,    59,     0,    63,    60,     0,    53,
      51,    52,     0,    65,     0,     0,     0,    54,    61
};

/* YYPGOTO[NTERM-NUM].  */
static const yytype_int16 yypgoto[] =
{
    -129,  -129,  -129,   311,  -129,  -129,  -129,  -129,  -129,   125,
    -129,  -129,   173,  -129,  -129,   123,  -129,  -129,   213,  -128,
    -129,  -129,  -129,  -129,    -1,   -21,   175,    -9,  -129,  -129,
    -129,   -35,  -129,   -18,   202
};

/* YYDEFGOTO[NTERM-NUM].  */
static const yytype_uint8 yydefgoto[] =
{
       0,     2,     3,   210,   117,   131,   152,   190,   182,   196,
     120,   121,   122,   175,   176,   177,   206,   223,    71,   138,
     167,   199,   212,   168,    43,    13,    14,    15,    16,    17,
      18,    44,    45,    19,    78
};

/* YYTABLE[YYPACT[STATE-NUM]] -- What to do in state STATE-NUM.  If
   positive, shift that token.  If negative, reduce the rule whose
   number is the opposite.  If YYTABLE_NINF, syntax error.  */
static const yytype_int16 yytable[] =
{
      12,    46,    47,   153,   183,    76,    95,    42,    62,    63,
      64,    65,    66,    67,    68,    96,   148,    72,    73,   100,
      77,    55,   197,    99,   180,   198,   103,    84,     4,     5,
       6,     7,    55,    55,    55,   184,     4,     5,     6,     7,
      55,    55,    87,    88,    89,   112,     1,   114,    97,    98,
     101,   102,   139,   140,   174,     5,     6,     7,   141,   107,
       8,    75,   146,    55,     9,    55,    10,    11,     8,    82,
      20,   213,     9,    55,    10,    11,    55,    83,   124,   125,
     113,   126,   127,   128,   225,   129,     8,    53,    72,   134,
       9,   118,    10,    11,   136,    77,    54,   200,   191,    40,
      -2,    21,    40,    41,    22,   201,    41,   133,    23,    24,
      25,    26,    27,    28,    29,    30,    31,    32,    33,    34,
     218,   219,   220,   221,    35,    36,    37,    79,   147,    80,
     179,   149,   150,    38,   222,    51,    52,    56,   169,   170,
     208,   171,    55,    22,   178,    55,    55,    23,    24,    25,
      26,    27,    28,    29,    30,    31,    32,    33,    34,   157,
      49,    50,   158,    35,    36,    37,   151,   109,   194,    81,
     209,    55,    38,   159,   160,   161,    57,   162,   163,    48,
      55,   164,    55,    49,    50,   202,   135,    58,    81,   165,
     205,   166,   178,    59,   187,   188,   211,   208,   110,   214,
      22,    60,    49,    50,    23,    24,    25,    26,    27,    28,
      29,    30,    31,    32,    33,    34,    61,   237,   230,   231,
      35,    36,    37,   157,    85,    86,   158,   217,    69,    38,
      70,    74,   157,   236,    81,   158,    90,   159,   160,   161,
      91,   162,   163,    92,    94,   164,   159,   160,   161,    93,
     162,   163,   104,   181,   164,   166,   157,    41,   105,   158,
     106,   108,   195,   119,   166,   157,   111,   123,   158,   116,
     159,   160,   161,   130,   162,   163,   142,   143,   164,   159,
     160,   161,   144,   162,   163,   115,   226,   164,   166,    49,
      50,   154,   145,   156,   185,   233,   155,   166,   186,   192,
     172,   189,   203,   215,   216,   224,   193,   227,   229,   232,
     234,   228,   235,   238,    39,   204,   207,   173,   137,   132
};

static const yytype_uint8 yycheck[] =
{
       1,    10,    11,   131,     4,    40,    32,     8,    26,    27,
      28,    29,    30,    31,    32,    29,    23,    35,    36,    32,
      41,    47,    32,    38,   152,    35,    32,    48,     4,     5,
       6,     7,    47,    47,    47,    35,     4,     5,     6,     7,
      47,    47,    51,    52,    53,    80,     3,    82,    32,    33,
      32,    33,    27,    28,     4,     5,     6,     7,    33,    33,
      36,    37,    33,    47,    40,    47,    42,    43,    36,    33,
       0,   199,    40,    47,    42,    43,    47,    41,    96,    97,
      81,    99,   100,   101,   212,   103,    36,    46,   106,   110,
      40,    92,    42,    43,   115,   116,     7,    32,    32,    36,
       0,     1,    36,    40,     4,    40,    40,   108,     8,     9,
      10,    11,    12,    13,    14,    15,    16,    17,    18,    19,
      19,    20,    21,    22,    24,    25,    26,    37,    33,    39,
     148,    33,    33,    33,    33,    44,    45,    31,   139,   140,
       1,   142,    47,     4,   145,    47,    47,     8,     9,    10,
      11,    12,    13,    14,    15,    16,    17,    18,    19,     1,
      42,    43,     4,    24,    25,    26,    33,    37,    33,    39,
      31,    47,    33,    15,    16,    17,     4,    19,    20,    38,
      47,    23,    47,    42,    43,   186,    37,     4,    39,    31,
     191,    33,   193,     6,    33,    34,   197,     1,    38,   200,
       4,     4,    42,    43,     8,     9,    10,    11,    12,    13,
      14,    15,    16,    17,    18,    19,     4,   235,   219,   220,
      24,    25,    26,     1,    49,    50,     4,    31,     4,    33,
       4,     4,     1,   234,    39,     4,     4,    15,    16,    17,
      35,    19,    20,    32,    36,    23,    15,    16,    17,    33,
      19,    20,     4,    31,    23,    33,     1,    40,    35,     4,
      30,     4,    31,     4,    33,     1,    41,     4,     4,    40,
      15,    16,    17,    35,    19,    20,    32,    37,    23,    15,
      16,    17,    39,    19,    20,    38,    31,    23,    33,    42,
      43,    33,    36,    41,     4,    31,    35,    33,    32,    37,
      35,    33,    33,     5,    33,    33,    39,    33,     4,     4,
      32,    41,    23,    33,     3,   190,   193,   144,   116,   106
};

/* YYSTOS[STATE-NUM] -- The symbol kind of the accessing symbol of
   state STATE-NUM.  */
static const yytype_int8 yystos[] =
{
       0,     3,    49,    50,     4,     5,     6,     7,    36,    40,
      42,    43,    72,    73,    74,    75,    76,    77,    78,    81,
       0,     1,     4,     8,     9,    10,    11,    12,    13,    14,
      15,    16,    17,    18,    19,    24,    25,    26,    33,    51,
      36,    40,    72,    72,    79,    80,    75,    75,    38,    42,
      43,    44,    45,    46,     7,    47,    31,     4,     4,     6,
       4,     4,    81,    81,    81,    81,    81,    81,    81,     4,
       4,    66,    81,    81,     4,    37,    79,    73,    82,    37,
      39,    39,    33,    41,    73,    74,    74,    75,    75,    75,
       4,    35,    32,    33,    36,    32,    29,    32,    33,    38,
      32,    32,    33,    32,     4,    35,    30,    33,     4,    37,
      38,    41,    79,    72,    79,    38,    40,    52,    72,     4,
      58,    59,    60,     4,    81,    81,    81,    81,    81,    81,
      35,    53,    66,    72,    73,    37,    73,    82,    67,    27,
      28,    33,    32,    37,    39,    36,    33,    33,    23,    33,
      33,    33,    54,    67,    33,    35,    41,     1,     4,    15,
      16,    17,    19,    20,    23,    31,    33,    68,    71,    72,
      72,    72,    35,    60,     4,    61,    62,    63,    72,    81,
      67,    31,    56,     4,    35,     4,    32,    33,    34,    33,
      55,    32,    37,    39,    33,    31,    57,    32,    35,    69,
      32,    40,    72,    33,    57,    72,    64,    63,     1,    31,
      51,    72,    70,    67,    72,     5,    33,    31,    19,    20,
      21,    22,    33,    65,    33,    67,    31,    33,    41,     4,
      72,    72,     4,    31,    32,    23,    72,    81,    33
};

/* YYR1[RULE-NUM] -- Symbol kind of the left-hand side of rule RULE-NUM.  */
static const yytype_int8 yyr1[] =
{
       0,    48,    49,    49,    50,    50,    50,    51,    51,    51,
      51,    51,    52,    51,    53,    51,    54,    51,    55,    51,
      56,    51,    51,    51,    51,    51,    51,    51,    51,    51,
      51,    51,    51,    51,    51,    57,    57,    58,    58,    59,
      59,    60,    60,    61,    61,    62,    62,    63,    63,    64,
      64,    65,    65,    65,    65,    66,    67,    67,    68,    68,
      68,    68,    69,    68,    70,    68,    68,    68,    71,    71,
      71,    71,    71,    71,    71,    72,    72,    72,    73,    73,
      73,    74,    74,    74,    75,    75,    75,    76,    76,    77,
      77,    78,    78,    78,    78,    78,    78,    78,    78,    78,
      79,    79,    80,    80,    81,    81,    81,    81,    82,    82
};

/* YYR2[RULE-NUM] -- Number of symbols on the right-hand side of rule RULE-NUM.  */
static const yytype_int8 yyr2[] =
{
       0,     2,     1,     2,     0,     2,     3,     5,     8,     7,
       7,     3,     0,     6,     0,     6,     0,     7,     0,     9,
       0,     8,     9,     5,     5,     5,     3,     7,     3,     5,
       3,     5,     5,     1,     1,     0,     2,     0,     1,     1,
       3,     1,     3,     0,     1,     1,     3,     1,     3,     0,
       2,     2,     2,     2,     4,     1,     0,     2,     4,     5,
       5,     8,     0,     5,     0,     6,     1,     1,     1,     1,
       1,     1,     1,     1,     1,     1,     5,     3,     1,     3,
       3,     1,     3,     3,     1,     2,     2,     1,     3,     1,
       2,     1,     1,     1,     1,     3,     4,     3,     5,     3,
       1,     3,     1,     3,     1,     4,     3,     6,     1,     3
};


enum { YYENOMEM = -2 };

#define yyerrok         (yyerrstatus = 0)
#define yyclearin       (yychar = TOK_YYEMPTY)

#define YYACCEPT        goto yyacceptlab
#define YYABORT         goto yyabortlab
#define YYERROR         goto yyerrorlab
#define YYNOMEM         goto yyexhaustedlab


#define YYRECOVERING()  (!!yyerrstatus)

#define YYBACKUP(Token, Value)                                    \
  do                                                              \
    if (yychar == TOK_YYEMPTY)                                        \
      {                                                           \
        yychar = (Token);                                         \
        yylval = (Value);                                         \
        YYPOPSTACK (yylen);                                       \
        yystate = *yyssp;                                         \
        YY_LAC_DISCARD ("YYBACKUP");                              \
        goto yybackup;                                            \
      }                                                           \
    else                                                          \
      {                                                           \
        yyerror (&yylloc, ctx, YY_("syntax error: cannot back up")); \
        YYERROR;                                                  \
      }                                                           \
  while (0)

/* Backward compatibility with an undocumented macro.
   Use TOK_YYerror or TOK_YYUNDEF. */
#define YYERRCODE TOK_YYUNDEF

/* YYLLOC_DEFAULT -- Set CURRENT to span from RHS[1] to RHS[N].
   If N is 0, then set CURRENT to the empty location which ends
   the previous symbol: RHS[0] (always defined).  */

#ifndef YYLLOC_DEFAULT
# define YYLLOC_DEFAULT(Current, Rhs, N)                                \
    do                                                                  \
      if (N)                                                            \
        {                                                               \
          (Current).first_line   = YYRHSLOC (Rhs, 1).first_line;        \
          (Current).first_column = YYRHSLOC (Rhs, 1).first_column;      \
          (Current).last_line    = YYRHSLOC (Rhs, N).last_line;         \
          (Current).last_column  = YYRHSLOC (Rhs, N).last_column;       \
        }                                                               \
      else                                                              \
        {                                                               \
          (Current).first_line   = (Current).last_line   =              \
            YYRHSLOC (Rhs, 0).last_line;                                \
          (Current).first_column = (Current).last_column =              \
            YYRHSLOC (Rhs, 0).last_column;                              \
        }                                                               \
    while (0)
#endif

#define YYRHSLOC(Rhs, K) ((Rhs)[K])


/* Enable debugging if requested.  */
#if YYDEBUG

# ifndef YYFPRINTF
#  include <stdio.h> /* INFRINGES ON USER NAME SPACE */
#  define YYFPRINTF fprintf
# endif

# define YYDPRINTF(Args)                        \
do {                                            \
  if (yydebug)                                  \
    YYFPRINTF Args;                             \
} while (0)


/* YYLOCATION_PRINT -- Print the location on the stream.
   This macro was not mandated originally: define only if we know
   we won't break user code: when these are the locations we know.  */

# ifndef YYLOCATION_PRINT

#  if defined YY_LOCATION_PRINT

   /* Temporary convenience wrapper in case some people defined the
      undocumented and private YY_LOCATION_PRINT macros.  */
#   define YYLOCATION_PRINT(File, Loc)  YY_LOCATION_PRINT(File, *(Loc))

#  elif defined YYLTYPE_IS_TRIVIAL && YYLTYPE_IS_TRIVIAL

/* Print *YYLOCP on YYO.  Private, do not rely on its existence. */

YY_ATTRIBUTE_UNUSED
static int
yy_location_print_ (FILE *yyo, YYLTYPE const * const yylocp)
{
  int res = 0;
  int end_col = 0 != yylocp->last_column ? yylocp->last_column - 1 : 0;
  if (0 <= yylocp->first_line)
    {
      res += YYFPRINTF (yyo, "%d", yylocp->first_line);
      if (0 <= yylocp->first_column)
        res += YYFPRINTF (yyo, ".%d", yylocp->first_column);
    }
  if (0 <= yylocp->last_line)
    {
      if (yylocp->first_line < yylocp->last_line)
        {
          res += YYFPRINTF (yyo, "-%d", yylocp->last_line);
          if (0 <= end_col)
            res += YYFPRINTF (yyo, ".%d", end_col);
        }
      else if (0 <= end_col && yylocp->first_column < end_col)
        res += YYFPRINTF (yyo, "-%d", end_col);
    }
  return res;
}

#   define YYLOCATION_PRINT  yy_location_print_

    /* Temporary convenience wrapper in case some people defined the
       undocumented and private YY_LOCATION_PRINT macros.  */
#   define YY_LOCATION_PRINT(File, Loc)  YYLOCATION_PRINT(File, &(Loc))

#  else

#   define YYLOCATION_PRINT(File, Loc) ((void) 0)
    /* Temporary convenience wrapper in case some people defined the
       undocumented and private YY_LOCATION_PRINT macros.  */
#   define YY_LOCATION_PRINT  YYLOCATION_PRINT

#  endif
# endif /* !defined YYLOCATION_PRINT */


# define YY_SYMBOL_PRINT(Title, Kind, Value, Location)                    \
do {                                                                      \
  if (yydebug)                                                            \
    {                                                                     \
      YYFPRINTF (stderr, "%s ", Title);                                   \
      yy_symbol_print (stderr,                                            \
                  Kind, Value, Location, ctx); \
      YYFPRINTF (stderr, "\n");                                           \
    }                                                                     \
} while (0)


/*-----------------------------------.
| Print this symbol's value on YYO.  |
`-----------------------------------*/

static void
yy_symbol_value_print (FILE *yyo,
                       yysymbol_kind_t yykind, YYSTYPE const * const yyvaluep, YYLTYPE const * const yylocationp, ParseCtx *ctx)
{
  FILE *yyoutput = yyo;
  YY_USE (yyoutput);
  YY_USE (yylocationp);
  YY_USE (ctx);
  if (!yyvaluep)
    return;
  YY_IGNORE_MAYBE_UNINITIALIZED_BEGIN
  YY_USE (yykind);
  YY_IGNORE_MAYBE_UNINITIALIZED_END
}


/*---------------------------.
| Print this symbol on YYO.  |
`---------------------------*/

static void
yy_symbol_print (FILE *yyo,
                 yysymbol_kind_t yykind, YYSTYPE const * const yyvaluep, YYLTYPE const * const yylocationp, ParseCtx *ctx)
{
  YYFPRINTF (yyo, "%s %s (",
             yykind < YYNTOKENS ? "token" : "nterm", yysymbol_name (yykind));

  YYLOCATION_PRINT (yyo, yylocationp);
  YYFPRINTF (yyo, ": ");
  yy_symbol_value_print (yyo, yykind, yyvaluep, yylocationp, ctx);
  YYFPRINTF (yyo, ")");
}

/*------------------------------------------------------------------.
| yy_stack_print -- Print the state stack from its BOTTOM up to its |
| TOP (included).                                                   |
`------------------------------------------------------------------*/

static void
yy_stack_print (yy_state_t *yybottom, yy_state_t *yytop)
{
  YYFPRINTF (stderr, "Stack now");
  for (; yybottom <= yytop; yybottom++)
    {
      int yybot = *yybottom;
      YYFPRINTF (stderr, " %d", yybot);
    }
  YYFPRINTF (stderr, "\n");
}

# define YY_STACK_PRINT(Bottom, Top)                            \
do {                                                            \
  if (yydebug)                                                  \
    yy_stack_print ((Bottom), (Top));                           \
} while (0)


/*------------------------------------------------.
| Report that the YYRULE is going to be reduced.  |
`------------------------------------------------*/

static void
yy_reduce_print (yy_state_t *yyssp, YYSTYPE *yyvsp, YYLTYPE *yylsp,
                 int yyrule, ParseCtx *ctx)
{
  int yylno = yyrline[yyrule];
  int yynrhs = yyr2[yyrule];
  int yyi;
  YYFPRINTF (stderr, "Reducing stack by rule %d (line %d):\n",
             yyrule - 1, yylno);
  /* The symbols being reduced.  */
  for (yyi = 0; yyi < yynrhs; yyi++)
    {
      YYFPRINTF (stderr, "   $%d = ", yyi + 1);
      yy_symbol_print (stderr,
                       YY_ACCESSING_SYMBOL (+yyssp[yyi + 1 - yynrhs]),
                       &yyvsp[(yyi + 1) - (yynrhs)],
                       &(yylsp[(yyi + 1) - (yynrhs)]), ctx);
      YYFPRINTF (stderr, "\n");
    }
}

# define YY_REDUCE_PRINT(Rule)          \
do {                                    \
  if (yydebug)                          \
    yy_reduce_print (yyssp, yyvsp, yylsp, Rule, ctx); \
} while (0)

/* Nonzero means print parse trace.  It is left uninitialized so that
   multiple parsers can coexist.  */
int yydebug;
#else /* !YYDEBUG */
# define YYDPRINTF(Args) ((void) 0)
# define YY_SYMBOL_PRINT(Title, Kind, Value, Location)
# define YY_STACK_PRINT(Bottom, Top)
# define YY_REDUCE_PRINT(Rule)
#endif /* !YYDEBUG */


/* YYINITDEPTH -- initial size of the parser's stacks.  */
#ifndef YYINITDEPTH
# define YYINITDEPTH 200
#endif

/* YYMAXDEPTH -- maximum size the stacks can grow to (effective only
   if the built-in stack extension method is used).

   Do not make this value too large; the results are undefined if
   YYSTACK_ALLOC_MAXIMUM < YYSTACK_BYTES (YYMAXDEPTH)
   evaluated with infinite-precision integer arithmetic.  */

#ifndef YYMAXDEPTH
# define YYMAXDEPTH 10000
#endif


/* Given a state stack such that *YYBOTTOM is its bottom, such that
   *YYTOP is either its top or is YYTOP_EMPTY to indicate an empty
   stack, and such that *YYCAPACITY is the maximum number of elements it
   can hold without a reallocation, make sure there is enough room to
   store YYADD more elements.  If not, allocate a new stack using
   YYSTACK_ALLOC, copy the existing elements, and adjust *YYBOTTOM,
   *YYTOP, and *YYCAPACITY to reflect the new capacity and memory
   location.  If *YYBOTTOM != YYBOTTOM_NO_FREE, then free the old stack
   using YYSTACK_FREE.  Return 0 if successful or if no reallocation is
   required.  Return YYENOMEM if memory is exhausted.  */
static int
yy_lac_stack_realloc (YYPTRDIFF_T *yycapacity, YYPTRDIFF_T yyadd,
#if YYDEBUG
                      char const *yydebug_prefix,
                      char const *yydebug_suffix,
#endif
                      yy_state_t **yybottom,
                      yy_state_t *yybottom_no_free,
                      yy_state_t **yytop, yy_state_t *yytop_empty)
{
  YYPTRDIFF_T yysize_old =
    *yytop == yytop_empty ? 0 : *yytop - *yybottom + 1;
  YYPTRDIFF_T yysize_new = yysize_old + yyadd;
  if (*yycapacity < yysize_new)
    {
      YYPTRDIFF_T yyalloc = 2 * yysize_new;
      yy_state_t *yybottom_new;
      /* Use YYMAXDEPTH for maximum stack size given that the stack
         should never need to grow larger than the main state stack
         needs to grow without LAC.  */
      if (YYMAXDEPTH < yysize_new)
        {
          YYDPRINTF ((stderr, "%smax size exceeded%s", yydebug_prefix,
                      yydebug_suffix));
          return YYENOMEM;
        }
      if (YYMAXDEPTH < yyalloc)
        yyalloc = YYMAXDEPTH;
      yybottom_new =
        YY_CAST (yy_state_t *,
                 YYSTACK_ALLOC (YY_CAST (YYSIZE_T,
                                         yyalloc * YYSIZEOF (*yybottom_new))));
      if (!yybottom_new)
        {
          YYDPRINTF ((stderr, "%srealloc failed%s", yydebug_prefix,
                      yydebug_suffix));
          return YYENOMEM;
        }
      if (*yytop != yytop_empty)
        {
          YYCOPY (yybottom_new, *yybottom, yysize_old);
          *yytop = yybottom_new + (yysize_old - 1);
        }
      if (*yybottom != yybottom_no_free)
        YYSTACK_FREE (*yybottom);
      *yybottom = yybottom_new;
      *yycapacity = yyalloc;
    }
  return 0;
}

/* Establish the initial context for the current lookahead if no initial
   context is currently established.

   We define a context as a snapshot of the parser stacks.  We define
   the initial context for a lookahead as the context in which the
   parser initially examines that lookahead in order to select a
   syntactic action.  Thus, if the lookahead eventually proves
   syntactically unacceptable (possibly in a later context reached via a
   series of reductions), the initial context can be used to determine
   the exact set of tokens that would be syntactically acceptable in the
   lookahead's place.  Moreover, it is the context after which any
   further semantic actions would be erroneous because they would be
   determined by a syntactically unacceptable token.

   YY_LAC_ESTABLISH should be invoked when a reduction is about to be
   performed in an inconsistent state (which, for the purposes of LAC,
   includes consistent states that don't know they're consistent because
   their default reductions have been disabled).  Iff there is a
   lookahead token, it should also be invoked before reporting a syntax
   error.  This latter case is for the sake of the debugging output.

   For parse.lac=full, the implementation of YY_LAC_ESTABLISH is as
   follows.  If no initial context is currently established for the
   current lookahead, then check if that lookahead can eventually be
   shifted if syntactic actions continue from the current context.
   Report a syntax error if it cannot.  */
#define YY_LAC_ESTABLISH                                                \
do {                                                                    \
  if (!yy_lac_established)                                              \
    {                                                                   \
      YYDPRINTF ((stderr,                                               \
                  "LAC: initial context established for %s\n",          \
                  yysymbol_name (yytoken)));                            \
      yy_lac_established = 1;                                           \
      switch (yy_lac (yyesa, &yyes, &yyes_capacity, yyssp, yytoken))    \
        {                                                               \
        case YYENOMEM:                                                  \
          YYNOMEM;                                                      \
        case 1:                                                         \
          goto yyerrlab;                                                \
        }                                                               \
    }                                                                   \
} while (0)

/* Discard any previous initial lookahead context because of Event,
   which may be a lookahead change or an invalidation of the currently
   established initial context for the current lookahead.

   The most common example of a lookahead change is a shift.  An example
   of both cases is syntax error recovery.  That is, a syntax error
   occurs when the lookahead is syntactically erroneous for the
   currently established initial context, so error recovery manipulates
   the parser stacks to try to find a new initial context in which the
   current lookahead is syntactically acceptable.  If it fails to find
   such a context, it discards the lookahead.  */
#if YYDEBUG
# define YY_LAC_DISCARD(Event)                                           \
do {                                                                     \
  if (yy_lac_established)                                                \
    {                                                                    \
      YYDPRINTF ((stderr, "LAC: initial context discarded due to "       \
                  Event "\n"));                                          \
      yy_lac_established = 0;                                            \
    }                                                                    \
} while (0)
#else
# define YY_LAC_DISCARD(Event) yy_lac_established = 0
#endif

/* Given the stack whose top is *YYSSP, return 0 iff YYTOKEN can
   eventually (after perhaps some reductions) be shifted, return 1 if
   not, or return YYENOMEM if memory is exhausted.  As preconditions and
   postconditions: *YYES_CAPACITY is the allocated size of the array to
   which *YYES points, and either *YYES = YYESA or *YYES points to an
   array allocated with YYSTACK_ALLOC.  yy_lac may overwrite the
   contents of either array, alter *YYES and *YYES_CAPACITY, and free
   any old *YYES other than YYESA.  */
static int
yy_lac (yy_state_t *yyesa, yy_state_t **yyes,
        YYPTRDIFF_T *yyes_capacity, yy_state_t *yyssp, yysymbol_kind_t yytoken)
{
  yy_state_t *yyes_prev = yyssp;
  yy_state_t *yyesp = yyes_prev;
  /* Reduce until we encounter a shift and thereby accept the token.  */
  YYDPRINTF ((stderr, "LAC: checking lookahead %s:", yysymbol_name (yytoken)));
  if (yytoken == YYSYMBOL_YYUNDEF)
    {
      YYDPRINTF ((stderr, " Always Err\n"));
      return 1;
    }
  while (1)
    {
      int yyrule = yypact[+*yyesp];
      if (yypact_value_is_default (yyrule)
          || (yyrule += yytoken) < 0 || YYLAST < yyrule
          || yycheck[yyrule] != yytoken)
        {
          /* Use the default action.  */
          yyrule = yydefact[+*yyesp];
          if (yyrule == 0)
            {
              YYDPRINTF ((stderr, " Err\n"));
              return 1;
            }
        }
      else
        {
          /* Use the action from yytable.  */
          yyrule = yytable[yyrule];
          if (yytable_value_is_error (yyrule))
            {
              YYDPRINTF ((stderr, " Err\n"));
              return 1;
            }
          if (0 < yyrule)
            {
              YYDPRINTF ((stderr, " S%d\n", yyrule));
              return 0;
            }
          yyrule = -yyrule;
        }
      /* By now we know we have to simulate a reduce.  */
      YYDPRINTF ((stderr, " R%d", yyrule - 1));
      {
        /* Pop the corresponding number of values from the stack.  */
        YYPTRDIFF_T yylen = yyr2[yyrule];
        /* First pop from the LAC stack as many tokens as possible.  */
        if (yyesp != yyes_prev)
          {
            YYPTRDIFF_T yysize = yyesp - *yyes + 1;
            if (yylen < yysize)
              {
                yyesp -= yylen;
                yylen = 0;
              }
            else
              {
                yyesp = yyes_prev;
                yylen -= yysize;
              }
          }
        /* Only afterwards look at the main stack.  */
        if (yylen)
          yyesp = yyes_prev -= yylen;
      }
      /* Push the resulting state of the reduction.  */
      {
        yy_state_fast_t yystate;
        {
          const int yylhs = yyr1[yyrule] - YYNTOKENS;
          const int yyi = yypgoto[yylhs] + *yyesp;
          yystate = (0 <= yyi && yyi <= YYLAST && yycheck[yyi] == *yyesp
                     ? yytable[yyi]
                     : yydefgoto[yylhs]);
        }
        if (yyesp == yyes_prev)
          {
            yyesp = *yyes;
            YY_IGNORE_USELESS_CAST_BEGIN
            *yyesp = YY_CAST (yy_state_t, yystate);
            YY_IGNORE_USELESS_CAST_END
          }
        else
          {
            if (yy_lac_stack_realloc (yyes_capacity, 1,
#if YYDEBUG
                                      " (", ")",
#endif
                                      yyes, yyesa, &yyesp, yyes_prev))
              {
                YYDPRINTF ((stderr, "\n"));
                return YYENOMEM;
              }
            YY_IGNORE_USELESS_CAST_BEGIN
            *++yyesp = YY_CAST (yy_state_t, yystate);
            YY_IGNORE_USELESS_CAST_END
          }
        YYDPRINTF ((stderr, " G%d", yystate));
      }
    }
}

/* Context of a parse error.  */
typedef struct
{
  yy_state_t *yyssp;
  yy_state_t *yyesa;
  yy_state_t **yyes;
  YYPTRDIFF_T *yyes_capacity;
  yysymbol_kind_t yytoken;
  YYLTYPE *yylloc;
} yypcontext_t;

/* Put in YYARG at most YYARGN of the expected tokens given the
   current YYCTX, and return the number of tokens stored in YYARG.  If
   YYARG is null, return the number of expected tokens (guaranteed to
   be less than YYNTOKENS).  Return YYENOMEM on memory exhaustion.
   Return 0 if there are more than YYARGN expected tokens, yet fill
   YYARG up to YYARGN. */
static int
yypcontext_expected_tokens (const yypcontext_t *yyctx,
                            yysymbol_kind_t yyarg[], int yyargn)
{
  /* Actual size of YYARG. */
  int yycount = 0;

  int yyx;
  for (yyx = 0; yyx < YYNTOKENS; ++yyx)
    {
      yysymbol_kind_t yysym = YY_CAST (yysymbol_kind_t, yyx);
      if (yysym != YYSYMBOL_YYerror && yysym != YYSYMBOL_YYUNDEF)
        switch (yy_lac (yyctx->yyesa, yyctx->yyes, yyctx->yyes_capacity, yyctx->yyssp, yysym))
          {
          case YYENOMEM:
            return YYENOMEM;
          case 1:
            continue;
          default:
            if (!yyarg)
              ++yycount;
            else if (yycount == yyargn)
              return 0;
            else
              yyarg[yycount++] = yysym;
          }
    }
  if (yyarg && yycount == 0 && 0 < yyargn)
    yyarg[0] = YYSYMBOL_YYEMPTY;
  return yycount;
}




/* The kind of the lookahead of this context.  */
static yysymbol_kind_t
yypcontext_token (const yypcontext_t *yyctx) YY_ATTRIBUTE_UNUSED;

static yysymbol_kind_t
yypcontext_token (const yypcontext_t *yyctx)
{
  return yyctx->yytoken;
}

/* The location of the lookahead of this context.  */
static YYLTYPE *
yypcontext_location (const yypcontext_t *yyctx) YY_ATTRIBUTE_UNUSED;

static YYLTYPE *
yypcontext_location (const yypcontext_t *yyctx)
{
  return yyctx->yylloc;
}

/* User defined function to report a syntax error.  */
static int
yyreport_syntax_error (const yypcontext_t *yyctx, ParseCtx *ctx);

/*-----------------------------------------------.
| Release the memory associated to this symbol.  |
`-----------------------------------------------*/

static void
yydestruct (const char *yymsg,
            yysymbol_kind_t yykind, YYSTYPE *yyvaluep, YYLTYPE *yylocationp, ParseCtx *ctx)
{
  YY_USE (yyvaluep);
  YY_USE (yylocationp);
  YY_USE (ctx);
  if (!yymsg)
    yymsg = "Deleting";
  YY_SYMBOL_PRINT (yymsg, yykind, yyvaluep, yylocationp);

  YY_IGNORE_MAYBE_UNINITIALIZED_BEGIN
  YY_USE (yykind);
  YY_IGNORE_MAYBE_UNINITIALIZED_END
}






/*----------.
| yyparse.  |
`----------*/

int
yyparse (ParseCtx *ctx)
{
/* Lookahead token kind.  */
int yychar;


/* The semantic value of the lookahead symbol.  */
/* Default value used for initialization, for pacifying older GCCs
   or non-GCC compilers.  */
YY_INITIAL_VALUE (static YYSTYPE yyval_default;)
YYSTYPE yylval YY_INITIAL_VALUE (= yyval_default);

/* Location data for the lookahead symbol.  */
static YYLTYPE yyloc_default
# if defined YYLTYPE_IS_TRIVIAL && YYLTYPE_IS_TRIVIAL
  = { 1, 1, 1, 1 }
# endif
;
YYLTYPE yylloc = yyloc_default;

    /* Number of syntax errors so far.  */
    int yynerrs = 0;

    yy_state_fast_t yystate = 0;
    /* Number of tokens to shift before error messages enabled.  */
    int yyerrstatus = 0;

    /* Refer to the stacks through separate pointers, to allow yyoverflow
       to reallocate them elsewhere.  */

    /* Their size.  */
    YYPTRDIFF_T yystacksize = YYINITDEPTH;

    /* The state stack: array, bottom, top.  */
    yy_state_t yyssa[YYINITDEPTH];
    yy_state_t *yyss = yyssa;
    yy_state_t *yyssp = yyss;

    /* The semantic value stack: array, bottom, top.  */
    YYSTYPE yyvsa[YYINITDEPTH];
    YYSTYPE *yyvs = yyvsa;
    YYSTYPE *yyvsp = yyvs;

    /* The location stack: array, bottom, top.  */
    YYLTYPE yylsa[YYINITDEPTH];
    YYLTYPE *yyls = yylsa;
    YYLTYPE *yylsp = yyls;

    yy_state_t yyesa[20];
    yy_state_t *yyes = yyesa;
    YYPTRDIFF_T yyes_capacity = 20 < YYMAXDEPTH ? 20 : YYMAXDEPTH;

  /* Whether LAC context is established.  A Boolean.  */
  int yy_lac_established = 0;
  int yyn;
  /* The return value of yyparse.  */
  int yyresult;
  /* Lookahead symbol kind.  */
  yysymbol_kind_t yytoken = YYSYMBOL_YYEMPTY;
  /* The variables used to return semantic value and location from the
     action routines.  */
  YYSTYPE yyval;
  YYLTYPE yyloc;

  /* The locations where the error started and ended.  */
  YYLTYPE yyerror_range[3];



#define YYPOPSTACK(N)   (yyvsp -= (N), yyssp -= (N), yylsp -= (N))

  /* The number of symbols on the RHS of the reduced rule.
     Keep to zero when no symbol should be popped.  */
  int yylen = 0;

  YYDPRINTF ((stderr, "Starting parse\n"));

  yychar = TOK_YYEMPTY; /* Cause a token to be read.  */


/* User initialization code.  */
#line 55 "grammar/parser.y"
{ yylloc = (Span){ ctx->file, 1, 1, 1, 1, 0, 0 }; }

#line 1554 "build2/gen/parser.c"

  yylsp[0] = yylloc;
  goto yysetstate;


/*------------------------------------------------------------.
| yynewstate -- push a new state, which is found in yystate.  |
`------------------------------------------------------------*/
yynewstate:
  /* In all cases, when you get here, the value and location stacks
     have just been pushed.  So pushing a state here evens the stacks.  */
  yyssp++;


/*--------------------------------------------------------------------.
| yysetstate -- set current state (the top of the stack) to yystate.  |
`--------------------------------------------------------------------*/
yysetstate:
  YYDPRINTF ((stderr, "Entering state %d\n", yystate));
  YY_ASSERT (0 <= yystate && yystate < YYNSTATES);
  YY_IGNORE_USELESS_CAST_BEGIN
  *yyssp = YY_CAST (yy_state_t, yystate);
  YY_IGNORE_USELESS_CAST_END
  YY_STACK_PRINT (yyss, yyssp);

  if (yyss + yystacksize - 1 <= yyssp)
#if !defined yyoverflow && !defined YYSTACK_RELOCATE
    YYNOMEM;
#else
    {
      /* Get the current used size of the three stacks, in elements.  */
      YYPTRDIFF_T yysize = yyssp - yyss + 1;

# if defined yyoverflow
      {
        /* Give user a chance to reallocate the stack.  Use copies of
           these so that the &'s don't force the real ones into
           memory.  */
        yy_state_t *yyss1 = yyss;
        YYSTYPE *yyvs1 = yyvs;
        YYLTYPE *yyls1 = yyls;

        /* Each stack pointer address is followed by the size of the
           data in use in that stack, in bytes.  This used to be a
           conditional around just the two extra args, but that might
           be undefined if yyoverflow is a macro.  */
        yyoverflow (YY_("memory exhausted"),
                    &yyss1, yysize * YYSIZEOF (*yyssp),
                    &yyvs1, yysize * YYSIZEOF (*yyvsp),
                    &yyls1, yysize * YYSIZEOF (*yylsp),
                    &yystacksize);
        yyss = yyss1;
        yyvs = yyvs1;
        yyls = yyls1;
      }
# else /* defined YYSTACK_RELOCATE */
      /* Extend the stack our own way.  */
      if (YYMAXDEPTH <= yystacksize)
        YYNOMEM;
      yystacksize *= 2;
      if (YYMAXDEPTH < yystacksize)
        yystacksize = YYMAXDEPTH;

      {
        yy_state_t *yyss1 = yyss;
        union yyalloc *yyptr =
          YY_CAST (union yyalloc *,
                   YYSTACK_ALLOC (YY_CAST (YYSIZE_T, YYSTACK_BYTES (yystacksize))));
        if (! yyptr)
          YYNOMEM;
        YYSTACK_RELOCATE (yyss_alloc, yyss);
        YYSTACK_RELOCATE (yyvs_alloc, yyvs);
        YYSTACK_RELOCATE (yyls_alloc, yyls);
#  undef YYSTACK_RELOCATE
        if (yyss1 != yyssa)
          YYSTACK_FREE (yyss1);
      }
# endif

      yyssp = yyss + yysize - 1;
      yyvsp = yyvs + yysize - 1;
      yylsp = yyls + yysize - 1;

      YY_IGNORE_USELESS_CAST_BEGIN
      YYDPRINTF ((stderr, "Stack size increased to %ld\n",
                  YY_CAST (long, yystacksize)));
      YY_IGNORE_USELESS_CAST_END

      if (yyss + yystacksize - 1 <= yyssp)
        YYABORT;
    }
#endif /* !defined yyoverflow && !defined YYSTACK_RELOCATE */


  if (yystate == YYFINAL)
    YYACCEPT;

  goto yybackup;


/*-----------.
| yybackup.  |
`-----------*/
yybackup:
  /* Do appropriate processing given the current state.  Read a
     lookahead token if we need one and don't already have one.  */

  /* First try to decide what to do without reference to lookahead token.  */
  yyn = yypact[yystate];
  if (yypact_value_is_default (yyn))
    goto yydefault;

  /* Not known => get a lookahead token if don't already have one.  */

  /* YYCHAR is either empty, or end-of-input, or a valid lookahead.  */
  if (yychar == TOK_YYEMPTY)
    {
      YYDPRINTF ((stderr, "Reading a token\n"));
      yychar = yylex (&yylval, &yylloc, SCANNER);
    }

  if (yychar <= TOK_YYEOF)
    {
      yychar = TOK_YYEOF;
      yytoken = YYSYMBOL_YYEOF;
      YYDPRINTF ((stderr, "Now at end of input.\n"));
    }
  else if (yychar == TOK_YYerror)
    {
      /* The scanner already issued an error message, process directly
         to error recovery.  But do not keep the error token as
         lookahead, it is too special and may lead us to an endless
         loop in error recovery. */
      yychar = TOK_YYUNDEF;
      yytoken = YYSYMBOL_YYerror;
      yyerror_range[1] = yylloc;
      goto yyerrlab1;
    }
  else
    {
      yytoken = YYTRANSLATE (yychar);
      YY_SYMBOL_PRINT ("Next token is", yytoken, &yylval, &yylloc);
    }

  /* If the proper action on seeing token YYTOKEN is to reduce or to
     detect an error, take that action.  */
  yyn += yytoken;
  if (yyn < 0 || YYLAST < yyn || yycheck[yyn] != yytoken)
    {
      YY_LAC_ESTABLISH;
      goto yydefault;
    }
  yyn = yytable[yyn];
  if (yyn <= 0)
    {
      if (yytable_value_is_error (yyn))
        goto yyerrlab;
      yyn = -yyn;
      YY_LAC_ESTABLISH;
      goto yyreduce;
    }

  /* Count tokens shifted since error; after three, turn off error
     status.  */
  if (yyerrstatus)
    yyerrstatus--;

  /* Shift the lookahead token.  */
  YY_SYMBOL_PRINT ("Shifting", yytoken, &yylval, &yylloc);
  yystate = yyn;
  YY_IGNORE_MAYBE_UNINITIALIZED_BEGIN
  *++yyvsp = yylval;
  YY_IGNORE_MAYBE_UNINITIALIZED_END
  *++yylsp = yylloc;

  /* Discard the shifted token.  */
  yychar = TOK_YYEMPTY;
  YY_LAC_DISCARD ("shift");
  goto yynewstate;


/*-----------------------------------------------------------.
| yydefault -- do the default action for the current state.  |
`-----------------------------------------------------------*/
yydefault:
  yyn = yydefact[yystate];
  if (yyn == 0)
    goto yyerrlab;
  goto yyreduce;


/*-----------------------------.
| yyreduce -- do a reduction.  |
`-----------------------------*/
yyreduce:
  /* yyn is the number of a rule to reduce with.  */
  yylen = yyr2[yyn];

  /* If YYLEN is nonzero, implement the default value of the action:
     '$$ = $1'.

     Otherwise, the following line sets YYVAL to garbage.
     This behavior is undocumented and Bison
     users should not rely upon it.  Assigning to YYVAL
     unconditionally makes the parser a bit smaller, and it avoids a
     GCC warning that YYVAL may be used uninitialized.  */
  yyval = yyvsp[1-yylen];

  /* Default location. */
  YYLLOC_DEFAULT (yyloc, (yylsp - yylen), yylen);
  yyerror_range[1] = yyloc;
  YY_REDUCE_PRINT (yyn);
  {
    int yychar_backup = yychar;
    switch (yyn)
      {
  case 3: /* start: "start of expression" expr  */
#line 100 "grammar/parser.y"
                                                   { ctx->expr = (yyvsp[0].expr); }
#line 1774 "build2/gen/parser.c"
    break;

  case 5: /* file: file stmt  */
#line 105 "grammar/parser.y"
                                                   { ast_stmt_add(ctx, (yyvsp[0].stmt)); }
#line 1780 "build2/gen/parser.c"
    break;

  case 6: /* file: file error '}'  */
#line 106 "grammar/parser.y"
                                                   { yyerrok; }
#line 1786 "build2/gen/parser.c"
    break;

  case 7: /* stmt: "param" "name" '=' expr ';'  */
#line 111 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_param(ctx, (yyloc), (yyvsp[-3].str), (yylsp[-3]), (yyvsp[-1].expr)); }
#line 1792 "build2/gen/parser.c"
    break;

  case 8: /* stmt: "param" "name" '=' expr "uncertain" expr '%' ';'  */
#line 113 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_param_range(ctx, (yyloc), (yyvsp[-6].str), (yylsp[-6]), (yyvsp[-4].expr), PR_PERCENT, (yyvsp[-2].expr)); }
#line 1798 "build2/gen/parser.c"
    break;

  case 9: /* stmt: "param" "name" '=' expr "uncertain" expr ';'  */
#line 115 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_param_range(ctx, (yyloc), (yyvsp[-5].str), (yylsp[-5]), (yyvsp[-3].expr), PR_INTERVAL, (yyvsp[-1].expr)); }
#line 1804 "build2/gen/parser.c"
    break;

  case 10: /* stmt: "param" "name" '=' expr "varying" expr ';'  */
#line 117 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_param_range(ctx, (yyloc), (yyvsp[-5].str), (yylsp[-5]), (yyvsp[-3].expr), PR_VARYING, (yyvsp[-1].expr)); }
#line 1810 "build2/gen/parser.c"
    break;

  case 11: /* stmt: "include" "string" ';'  */
#line 118 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_include(ctx, (yyloc), (yyvsp[-1].str), (yylsp[-1])); }
#line 1816 "build2/gen/parser.c"
    break;

  case 12: /* $@1: %empty  */
#line 119 "grammar/parser.y"
                                                   { ast_open(ctx, ast_join((yylsp[-2]), (yylsp[0])), (yyvsp[-2].str), (yylsp[-2]), (yyvsp[-1].str), (yylsp[-1])); }
#line 1822 "build2/gen/parser.c"
    break;

  case 13: /* stmt: "name" "name" '{' $@1 items '}'  */
#line 120 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_block_stmt(ctx, (yyloc), ST_ELEMENT); }
#line 1828 "build2/gen/parser.c"
    break;

  case 14: /* $@2: %empty  */
#line 121 "grammar/parser.y"
                                                   { ast_open(ctx, ast_join((yylsp[-2]), (yylsp[0])), (yyvsp[-2].str), (yylsp[-2]), (yyvsp[-1].str), (yylsp[-1])); }
#line 1834 "build2/gen/parser.c"
    break;

  case 15: /* stmt: "frame" "name" '{' $@2 items '}'  */
#line 122 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_block_stmt(ctx, (yyloc), ST_FRAME); }
#line 1840 "build2/gen/parser.c"
    break;

  case 16: /* $@3: %empty  */
#line 123 "grammar/parser.y"
                                                   { ast_open(ctx, ast_join((yylsp[-3]), (yylsp[0])), (yyvsp[-2].str), (yylsp[-2]), (yyvsp[-1].str), (yylsp[-1])); }
#line 1846 "build2/gen/parser.c"
    break;

  case 17: /* stmt: "analysis" "name" "name" '{' $@3 items '}'  */
#line 124 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_block_stmt(ctx, (yyloc), ST_ANALYSIS); }
#line 1852 "build2/gen/parser.c"
    break;

  case 18: /* $@4: %empty  */
#line 125 "grammar/parser.y"
                                                   { ast_open_module(ctx, ast_join((yylsp[-5]), (yylsp[0])), (yyvsp[-4].str), (yylsp[-4]), (yyvsp[-2].args)); }
#line 1858 "build2/gen/parser.c"
    break;

  case 19: /* stmt: "module" "name" '(' formals ')' '{' $@4 stmts '}'  */
#line 126 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_module(ctx, (yyloc), (yylsp[0])); }
#line 1864 "build2/gen/parser.c"
    break;

  case 20: /* $@5: %empty  */
#line 127 "grammar/parser.y"
                                                   { ast_open_for(ctx, ast_join((yylsp[-4]), (yylsp[0])), (yyvsp[-3].str), (yylsp[-3]), (yyvsp[-2].str), (yylsp[-2]), (yyvsp[-1].expr)); }
#line 1870 "build2/gen/parser.c"
    break;

  case 21: /* stmt: "for" "name" "name" expr '{' $@5 stmts '}'  */
#line 128 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_for(ctx, (yyloc)); }
#line 1876 "build2/gen/parser.c"
    break;

  case 22: /* stmt: "instance" path '=' "name" '(' actuals ')' placements ';'  */
#line 130 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_named(ctx, ast_instance(ctx, (yyloc), NULL, (yylsp[-7]), (yyvsp[-5].str), (yylsp[-5]), (yyvsp[-3].args), (yyvsp[-1].placements)), (yyvsp[-7].path)); }
#line 1882 "build2/gen/parser.c"
    break;

  case 23: /* stmt: "connect" path "--" path ';'  */
#line 131 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_link(ctx, (yyloc), ST_CONNECT, NULL, (yyloc), (yyvsp[-3].path), (yyvsp[-1].path)); }
#line 1888 "build2/gen/parser.c"
    break;

  case 24: /* stmt: "wire" selection "->" selection ';'  */
#line 132 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_wire(ctx, (yyloc), (yyvsp[-3].sel), (yyvsp[-1].sel)); }
#line 1894 "build2/gen/parser.c"
    break;

  case 25: /* stmt: "clamp" path '=' path ';'  */
#line 133 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_named(ctx, ast_link(ctx, (yyloc), ST_CLAMP, NULL, (yylsp[-3]), (yyvsp[-1].path), NULL), (yyvsp[-3].path)); }
#line 1900 "build2/gen/parser.c"
    break;

  case 26: /* stmt: "clamp" path ';'  */
#line 134 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_link(ctx, (yyloc), ST_CLAMP, NULL, (yyloc), (yyvsp[-1].path), NULL); }
#line 1906 "build2/gen/parser.c"
    break;

  case 27: /* stmt: "motor" path ':' path "on" path ';'  */
#line 135 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_named(ctx, ast_link(ctx, (yyloc), ST_MOTOR, NULL, (yylsp[-5]), (yyvsp[-3].path), (yyvsp[-1].path)), (yyvsp[-5].path)); }
#line 1912 "build2/gen/parser.c"
    break;

  case 28: /* stmt: "free" path ';'  */
#line 136 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_link(ctx, (yyloc), ST_FREE, NULL, (yyloc), (yyvsp[-1].path), NULL); }
#line 1918 "build2/gen/parser.c"
    break;

  case 29: /* stmt: "port" path '=' path ';'  */
#line 137 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_named(ctx, ast_link(ctx, (yyloc), ST_PORT, NULL, (yylsp[-3]), (yyvsp[-1].path), NULL), (yyvsp[-3].path)); }
#line 1924 "build2/gen/parser.c"
    break;

  case 30: /* stmt: "input" path ';'  */
#line 138 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_named(ctx, ast_link(ctx, (yyloc), ST_INPUT, NULL, (yylsp[-1]), NULL, NULL), (yyvsp[-1].path)); }
#line 1930 "build2/gen/parser.c"
    break;

  case 31: /* stmt: "input" path '=' path ';'  */
#line 139 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_named(ctx, ast_link(ctx, (yyloc), ST_INPUT, NULL, (yylsp[-3]), (yyvsp[-1].path), NULL), (yyvsp[-3].path)); }
#line 1936 "build2/gen/parser.c"
    break;

  case 32: /* stmt: "output" path '=' path ';'  */
#line 140 "grammar/parser.y"
                                                   { (yyval.stmt) = ast_named(ctx, ast_link(ctx, (yyloc), ST_OUTPUT, NULL, (yylsp[-3]), (yyvsp[-1].path), NULL), (yyvsp[-3].path)); }
#line 1942 "build2/gen/parser.c"
    break;

  case 33: /* stmt: ';'  */
#line 141 "grammar/parser.y"
                                                   { (yyval.stmt) = NULL; if (in_step(ctx)) yyerrok; }
#line 1948 "build2/gen/parser.c"
    break;

  case 34: /* stmt: error  */
#line 142 "grammar/parser.y"
                                                   { (yyval.stmt) = NULL; }
#line 1954 "build2/gen/parser.c"
    break;

  case 36: /* stmts: stmts stmt  */
#line 147 "grammar/parser.y"
                                                   { ast_stmt_add(ctx, (yyvsp[0].stmt)); }
#line 1960 "build2/gen/parser.c"
    break;

  case 37: /* formals: %empty  */
#line 151 "grammar/parser.y"
                                                   { (yyval.args) = ast_args(ctx); }
#line 1966 "build2/gen/parser.c"
    break;

  case 39: /* formal_list: formal  */
#line 156 "grammar/parser.y"
                                                   { (yyval.args) = ast_args_add(ctx, ast_args(ctx), (yyvsp[0].arg)); }
#line 1972 "build2/gen/parser.c"
    break;

  case 40: /* formal_list: formal_list ',' formal  */
#line 157 "grammar/parser.y"
                                                   { (yyval.args) = ast_args_add(ctx, (yyvsp[-2].args), (yyvsp[0].arg)); }
#line 1978 "build2/gen/parser.c"
    break;

  case 41: /* formal: "name"  */
#line 161 "grammar/parser.y"
                                                   { (yyval.arg) = ast_arg(ctx, (yyvsp[0].str), (yylsp[0]), NULL); }
#line 1984 "build2/gen/parser.c"
    break;

  case 42: /* formal: "name" '=' expr  */
#line 162 "grammar/parser.y"
                                                   { (yyval.arg) = ast_arg(ctx, (yyvsp[-2].str), (yylsp[-2]), (yyvsp[0].expr)); }
#line 1990 "build2/gen/parser.c"
    break;

  case 43: /* actuals: %empty  */
#line 166 "grammar/parser.y"
                                                   { (yyval.args) = ast_args(ctx); }
#line 1996 "build2/gen/parser.c"
    break;

  case 45: /* actual_list: actual  */
#line 171 "grammar/parser.y"
                                                   { (yyval.args) = ast_args_add(ctx, ast_args(ctx), (yyvsp[0].arg)); }
#line 2002 "build2/gen/parser.c"
    break;

  case 46: /* actual_list: actual_list ',' actual  */
#line 172 "grammar/parser.y"
                                                   { (yyval.args) = ast_args_add(ctx, (yyvsp[-2].args), (yyvsp[0].arg)); }
#line 2008 "build2/gen/parser.c"
    break;

  case 47: /* actual: expr  */
#line 176 "grammar/parser.y"
                                                   { (yyval.arg) = ast_arg(ctx, NULL, (yylsp[0]), (yyvsp[0].expr)); }
#line 2014 "build2/gen/parser.c"
    break;

  case 48: /* actual: "name" '=' expr  */
#line 177 "grammar/parser.y"
                                                   { (yyval.arg) = ast_arg(ctx, (yyvsp[-2].str), (yylsp[-2]), (yyvsp[0].expr)); }
#line 2020 "build2/gen/parser.c"
    break;

  case 49: /* placements: %empty  */
#line 181 "grammar/parser.y"
                                                   { (yyval.placements) = ast_placements(ctx); }
#line 2026 "build2/gen/parser.c"
    break;

  case 50: /* placements: placements placement  */
#line 182 "grammar/parser.y"
                                                   { (yyval.placements) = ast_placements_add(ctx, (yyvsp[-1].placements), (yyvsp[0].placement)); }
#line 2032 "build2/gen/parser.c"
    break;

  case 51: /* placement: "at" expr  */
#line 186 "grammar/parser.y"
                                                   { (yyval.placement) = ast_placement(ctx, (yyloc), PL_AT, (yyvsp[0].expr), NULL, (yyloc), NULL); }
#line 2038 "build2/gen/parser.c"
    break;

  case 52: /* placement: "rotate" expr  */
#line 187 "grammar/parser.y"
                                                   { (yyval.placement) = ast_placement(ctx, (yyloc), PL_ROTATE, (yyvsp[0].expr), NULL, (yyloc), NULL); }
#line 2044 "build2/gen/parser.c"
    break;

  case 53: /* placement: "frame" "name"  */
#line 188 "grammar/parser.y"
                                                   { (yyval.placement) = ast_placement(ctx, (yyloc), PL_IN_FRAME, NULL, (yyvsp[0].str), (yylsp[0]), NULL); }
#line 2050 "build2/gen/parser.c"
    break;

  case 54: /* placement: "mate" "name" "on" path  */
#line 189 "grammar/parser.y"
                                                   { (yyval.placement) = ast_placement(ctx, (yyloc), PL_MATE, NULL, (yyvsp[-2].str), (yylsp[-2]), (yyvsp[0].path)); }
#line 2056 "build2/gen/parser.c"
    break;

  case 55: /* selection: path  */
#line 194 "grammar/parser.y"
                                                   { (yyval.sel) = ast_selection(ctx, (yyloc), (yyvsp[0].path)); }
#line 2062 "build2/gen/parser.c"
    break;

  case 57: /* items: items item  */
#line 200 "grammar/parser.y"
                                                   { ast_item_add(ctx, (yyvsp[0].item)); }
#line 2068 "build2/gen/parser.c"
    break;

  case 58: /* item: fieldname '=' expr ';'  */
#line 204 "grammar/parser.y"
                                                   { (yyval.item) = ast_field(ctx, (yyloc), (yyvsp[-3].str), (yylsp[-3]), (yyvsp[-1].expr)); }
#line 2074 "build2/gen/parser.c"
    break;

  case 59: /* item: "name" "name" '=' expr ';'  */
#line 205 "grammar/parser.y"
                                                   { (yyval.item) = ast_qualified(ctx, (yyloc), (yyvsp[-4].str), (yylsp[-4]), (yyvsp[-3].str), (yylsp[-3]), (yyvsp[-1].expr)); }
#line 2080 "build2/gen/parser.c"
    break;

  case 60: /* item: "port" "name" '=' expr ';'  */
#line 206 "grammar/parser.y"
                                                   { (yyval.item) = ast_qualified(ctx, (yyloc), (yyvsp[-4].str), (yylsp[-4]), (yyvsp[-3].str), (yylsp[-3]), (yyvsp[-1].expr)); }
#line 2086 "build2/gen/parser.c"
    break;

  case 61: /* item: "port" "name" '[' "number" ']' '=' expr ';'  */
#line 207 "grammar/parser.y"
                                                   { (yyval.item) = ast_qualified(ctx, (yyloc), (yyvsp[-7].str), (yylsp[-7]), ast_indexed_name(ctx, (yyvsp[-6].str), (yylsp[-4]), &(yyvsp[-4].number)), ast_join((yylsp[-6]), (yylsp[-3])), (yyvsp[-1].expr)); }
#line 2092 "build2/gen/parser.c"
    break;

  case 62: /* $@6: %empty  */
#line 208 "grammar/parser.y"
                                                   { ast_open(ctx, ast_join((yylsp[-1]), (yylsp[0])), (yyvsp[-1].str), (yylsp[-1]), NULL, (yylsp[-1])); }
#line 2098 "build2/gen/parser.c"
    break;

  case 63: /* item: "name" '{' $@6 items '}'  */
#line 209 "grammar/parser.y"
                                                   { (yyval.item) = ast_item_block(ctx, (yyloc)); }
#line 2104 "build2/gen/parser.c"
    break;

  case 64: /* $@7: %empty  */
#line 210 "grammar/parser.y"
                                                   { ast_open(ctx, ast_join((yylsp[-2]), (yylsp[0])), (yyvsp[-2].str), (yylsp[-2]), (yyvsp[-1].str), (yylsp[-1])); }
#line 2110 "build2/gen/parser.c"
    break;

  case 65: /* item: "name" "name" '{' $@7 items '}'  */
#line 211 "grammar/parser.y"
                                                   { (yyval.item) = ast_item_block(ctx, (yyloc)); }
#line 2116 "build2/gen/parser.c"
    break;

  case 66: /* item: ';'  */
#line 212 "grammar/parser.y"
                                                   { (yyval.item) = NULL; if (in_step(ctx)) yyerrok; }
#line 2122 "build2/gen/parser.c"
    break;

  case 67: /* item: error  */
#line 213 "grammar/parser.y"
                                                   { (yyval.item) = NULL; }
#line 2128 "build2/gen/parser.c"
    break;

  case 76: /* expr: sum ':' sum ':' sum  */
#line 224 "grammar/parser.y"
                                                   { (yyval.expr) = ast_range(ctx, (yyloc), (yyvsp[-4].expr), (yyvsp[-2].expr), (yyvsp[0].expr)); }
#line 2134 "build2/gen/parser.c"
    break;

  case 77: /* expr: sum ':' sum  */
#line 225 "grammar/parser.y"
                                                   { (yyval.expr) = ast_range(ctx, (yyloc), (yyvsp[-2].expr), NULL, (yyvsp[0].expr)); }
#line 2140 "build2/gen/parser.c"
    break;

  case 79: /* sum: sum '+' term  */
#line 230 "grammar/parser.y"
                                                   { (yyval.expr) = ast_binop(ctx, (yyloc), '+', (yyvsp[-2].expr), (yyvsp[0].expr)); }
#line 2146 "build2/gen/parser.c"
    break;

  case 80: /* sum: sum '-' term  */
#line 231 "grammar/parser.y"
                                                   { (yyval.expr) = ast_binop(ctx, (yyloc), '-', (yyvsp[-2].expr), (yyvsp[0].expr)); }
#line 2152 "build2/gen/parser.c"
    break;

  case 82: /* term: term '*' unary  */
#line 236 "grammar/parser.y"
                                                   { (yyval.expr) = ast_binop(ctx, (yyloc), '*', (yyvsp[-2].expr), (yyvsp[0].expr)); }
#line 2158 "build2/gen/parser.c"
    break;

  case 83: /* term: term '/' unary  */
#line 237 "grammar/parser.y"
                                                   { (yyval.expr) = ast_binop(ctx, (yyloc), '/', (yyvsp[-2].expr), (yyvsp[0].expr)); }
#line 2164 "build2/gen/parser.c"
    break;

  case 85: /* unary: '-' unary  */
#line 243 "grammar/parser.y"
                                                   { (yyval.expr) = ast_neg(ctx, (yyloc), (yyvsp[0].expr)); }
#line 2170 "build2/gen/parser.c"
    break;

  case 86: /* unary: '+' unary  */
#line 244 "grammar/parser.y"
                                                   { (yyval.expr) = (yyvsp[0].expr); }
#line 2176 "build2/gen/parser.c"
    break;

  case 88: /* power: postfix '^' unary  */
#line 249 "grammar/parser.y"
                                                   { (yyval.expr) = ast_binop(ctx, (yyloc), '^', (yyvsp[-2].expr), (yyvsp[0].expr)); }
#line 2182 "build2/gen/parser.c"
    break;

  case 90: /* postfix: primary "unit"  */
#line 254 "grammar/parser.y"
                                                   { (yyval.expr) = ast_with_unit(ctx, (yyloc), (yyvsp[-1].expr), (yylsp[0]), (yyvsp[0].str)); }
#line 2188 "build2/gen/parser.c"
    break;

  case 91: /* primary: "number"  */
#line 258 "grammar/parser.y"
                                                   { (yyval.expr) = ast_num(ctx, (yyloc), (yyvsp[0].number)); }
#line 2194 "build2/gen/parser.c"
    break;

  case 92: /* primary: "string"  */
#line 259 "grammar/parser.y"
                                                   { (yyval.expr) = ast_string(ctx, (yyloc), (yyvsp[0].str)); }
#line 2200 "build2/gen/parser.c"
    break;

  case 93: /* primary: "unit"  */
#line 260 "grammar/parser.y"
                                                   { (yyval.expr) = ast_unit(ctx, (yyloc), (yyvsp[0].str)); }
#line 2206 "build2/gen/parser.c"
    break;

  case 94: /* primary: path  */
#line 261 "grammar/parser.y"
                                                   { (yyval.expr) = ast_name(ctx, (yyloc), (yyvsp[0].path)); }
#line 2212 "build2/gen/parser.c"
    break;

  case 95: /* primary: "name" '(' ')'  */
#line 262 "grammar/parser.y"
                                                   { (yyval.expr) = ast_call(ctx, (yyloc), (yyvsp[-2].str), NULL); }
#line 2218 "build2/gen/parser.c"
    break;

  case 96: /* primary: "name" '(' list ')'  */
#line 263 "grammar/parser.y"
                                                   { (yyval.expr) = ast_call(ctx, (yyloc), (yyvsp[-3].str), (yyvsp[-1].expr)); }
#line 2224 "build2/gen/parser.c"
    break;

  case 97: /* primary: '(' expr ')'  */
#line 264 "grammar/parser.y"
                                                   { (yyval.expr) = (yyvsp[-1].expr); }
#line 2230 "build2/gen/parser.c"
    break;

  case 98: /* primary: '(' expr ',' list ')'  */
#line 265 "grammar/parser.y"
                                                   { (yyval.expr) = ast_tuple(ctx, (yyloc), (yyvsp[-3].expr), (yyvsp[-1].expr)); }
#line 2236 "build2/gen/parser.c"
    break;

  case 99: /* primary: '[' rows ']'  */
#line 266 "grammar/parser.y"
                                                   { (yyval.expr) = ast_matrix_end(ctx, (yyloc), (yyvsp[-1].expr)); }
#line 2242 "build2/gen/parser.c"
    break;

  case 100: /* list: expr  */
#line 270 "grammar/parser.y"
                                                   { (yyval.expr) = ast_list(ctx, (yyvsp[0].expr)); }
#line 2248 "build2/gen/parser.c"
    break;

  case 101: /* list: list ',' expr  */
#line 271 "grammar/parser.y"
                                                   { (yyval.expr) = ast_list_add(ctx, (yyvsp[-2].expr), (yyvsp[0].expr)); }
#line 2254 "build2/gen/parser.c"
    break;

  case 102: /* rows: list  */
#line 275 "grammar/parser.y"
                                                   { (yyval.expr) = ast_matrix(ctx, (yyvsp[0].expr)); }
#line 2260 "build2/gen/parser.c"
    break;

  case 103: /* rows: rows ';' list  */
#line 276 "grammar/parser.y"
                                                   { (yyval.expr) = ast_matrix_add(ctx, (yyvsp[-2].expr), (yylsp[0]), (yyvsp[0].expr)); }
#line 2266 "build2/gen/parser.c"
    break;

  case 104: /* path: "name"  */
#line 281 "grammar/parser.y"
                                                   { (yyval.path) = ast_path(ctx, (yylsp[0]), (yyvsp[0].str)); }
#line 2272 "build2/gen/parser.c"
    break;

  case 105: /* path: "name" '[' index ']'  */
#line 282 "grammar/parser.y"
                                                   { (yyval.path) = ast_path_index(ctx, ast_path(ctx, (yylsp[-3]), (yyvsp[-3].str)), (yyloc), (yyvsp[-1].expr)); }
#line 2278 "build2/gen/parser.c"
    break;

  case 106: /* path: path '.' "name"  */
#line 283 "grammar/parser.y"
                                                   { (yyval.path) = ast_path_add(ctx, (yyvsp[-2].path), (yyloc), (yylsp[0]), (yyvsp[0].str)); }
#line 2284 "build2/gen/parser.c"
    break;

  case 107: /* path: path '.' "name" '[' index ']'  */
#line 284 "grammar/parser.y"
                                                   { (yyval.path) = ast_path_index(ctx, ast_path_add(ctx, (yyvsp[-5].path), (yyloc), (yylsp[-3]), (yyvsp[-3].str)), (yyloc), (yyvsp[-1].expr)); }
#line 2290 "build2/gen/parser.c"
    break;

  case 109: /* index: sum ':' sum  */
#line 289 "grammar/parser.y"
                                                   { (yyval.expr) = ast_channels(ctx, (yyloc), (yyvsp[-2].expr), (yyvsp[0].expr)); }
#line 2296 "build2/gen/parser.c"
    break;


#line 2300 "build2/gen/parser.c"

        default: break;
      }
    if (yychar_backup != yychar)
      YY_LAC_DISCARD ("yychar change");
  }
  /* User semantic actions sometimes alter yychar, and that requires
     that yytoken be updated with the new translation.  We take the
     approach of translating immediately before every use of yytoken.
     One alternative is translating here after every semantic action,
     but that translation would be missed if the semantic action invokes
     YYABORT, YYACCEPT, or YYERROR immediately after altering yychar or
     if it invokes YYBACKUP.  In the case of YYABORT or YYACCEPT, an
     incorrect destructor might then be invoked immediately.  In the
     case of YYERROR or YYBACKUP, subsequent parser actions might lead
     to an incorrect destructor call or verbose syntax error message
     before the lookahead is translated.  */
  YY_SYMBOL_PRINT ("-> $$ =", YY_CAST (yysymbol_kind_t, yyr1[yyn]), &yyval, &yyloc);

  YYPOPSTACK (yylen);
  yylen = 0;

  *++yyvsp = yyval;
  *++yylsp = yyloc;

  /* Now 'shift' the result of the reduction.  Determine what state
     that goes to, based on the state we popped back to and the rule
     number reduced by.  */
  {
    const int yylhs = yyr1[yyn] - YYNTOKENS;
    const int yyi = yypgoto[yylhs] + *yyssp;
    yystate = (0 <= yyi && yyi <= YYLAST && yycheck[yyi] == *yyssp
               ? yytable[yyi]
               : yydefgoto[yylhs]);
  }

  goto yynewstate;


/*--------------------------------------.
| yyerrlab -- here on detecting error.  |
`--------------------------------------*/
yyerrlab:
  /* Make sure we have latest lookahead translation.  See comments at
     user semantic actions for why this is necessary.  */
  yytoken = yychar == TOK_YYEMPTY ? YYSYMBOL_YYEMPTY : YYTRANSLATE (yychar);
  /* If not already recovering from an error, report this error.  */
  if (!yyerrstatus)
    {
      ++yynerrs;
      {
        yypcontext_t yyctx
          = {yyssp, yyesa, &yyes, &yyes_capacity, yytoken, &yylloc};
        if (yychar != TOK_YYEMPTY)
          YY_LAC_ESTABLISH;
        if (yyreport_syntax_error (&yyctx, ctx) == 2)
          YYNOMEM;
      }
    }

  yyerror_range[1] = yylloc;
  if (yyerrstatus == 3)
    {
      /* If just tried and failed to reuse lookahead token after an
         error, discard it.  */

      if (yychar <= TOK_YYEOF)
        {
          /* Return failure if at end of input.  */
          if (yychar == TOK_YYEOF)
            YYABORT;
        }
      else
        {
          yydestruct ("Error: discarding",
                      yytoken, &yylval, &yylloc, ctx);
          yychar = TOK_YYEMPTY;
        }
    }

  /* Else will try to reuse lookahead token after shifting the error
     token.  */
  goto yyerrlab1;


/*---------------------------------------------------.
| yyerrorlab -- error raised explicitly by YYERROR.  |
`---------------------------------------------------*/
yyerrorlab:
  /* Pacify compilers when the user code never invokes YYERROR and the
     label yyerrorlab therefore never appears in user code.  */
  if (0)
    YYERROR;
  ++yynerrs;

  /* Do not reclaim the symbols of the rule whose action triggered
     this YYERROR.  */
  YYPOPSTACK (yylen);
  yylen = 0;
  YY_STACK_PRINT (yyss, yyssp);
  yystate = *yyssp;
  goto yyerrlab1;


/*-------------------------------------------------------------.
| yyerrlab1 -- common code for both syntax error and YYERROR.  |
`-------------------------------------------------------------*/
yyerrlab1:
  yyerrstatus = 3;      /* Each real token shifted decrements this.  */

  /* Pop stack until we find a state that shifts the error token.  */
  for (;;)
    {
      yyn = yypact[yystate];
      if (!yypact_value_is_default (yyn))
        {
          yyn += YYSYMBOL_YYerror;
          if (0 <= yyn && yyn <= YYLAST && yycheck[yyn] == YYSYMBOL_YYerror)
            {
              yyn = yytable[yyn];
              if (0 < yyn)
                break;
            }
        }

      /* Pop the current state because it cannot handle the error token.  */
      if (yyssp == yyss)
        YYABORT;

      yyerror_range[1] = *yylsp;
      yydestruct ("Error: popping",
                  YY_ACCESSING_SYMBOL (yystate), yyvsp, yylsp, ctx);
      YYPOPSTACK (1);
      yystate = *yyssp;
      YY_STACK_PRINT (yyss, yyssp);
    }

  /* If the stack popping above didn't lose the initial context for the
     current lookahead token, the shift below will for sure.  */
  YY_LAC_DISCARD ("error recovery");

  YY_IGNORE_MAYBE_UNINITIALIZED_BEGIN
  *++yyvsp = yylval;
  YY_IGNORE_MAYBE_UNINITIALIZED_END

  yyerror_range[2] = yylloc;
  ++yylsp;
  YYLLOC_DEFAULT (*yylsp, yyerror_range, 2);

  /* Shift the error token.  */
  YY_SYMBOL_PRINT ("Shifting", YY_ACCESSING_SYMBOL (yyn), yyvsp, yylsp);

  yystate = yyn;
  goto yynewstate;


/*-------------------------------------.
| yyacceptlab -- YYACCEPT comes here.  |
`-------------------------------------*/
yyacceptlab:
  yyresult = 0;
  goto yyreturnlab;


/*-----------------------------------.
| yyabortlab -- YYABORT comes here.  |
`-----------------------------------*/
yyabortlab:
  yyresult = 1;
  goto yyreturnlab;


/*-----------------------------------------------------------.
| yyexhaustedlab -- YYNOMEM (memory exhaustion) comes here.  |
`-----------------------------------------------------------*/
yyexhaustedlab:
  yyerror (&yylloc, ctx, YY_("memory exhausted"));
  yyresult = 2;
  goto yyreturnlab;


/*----------------------------------------------------------.
| yyreturnlab -- parsing is finished, clean up and return.  |
`----------------------------------------------------------*/
yyreturnlab:
  if (yychar != TOK_YYEMPTY)
    {
      /* Make sure we have latest lookahead translation.  See comments at
         user semantic actions for why this is necessary.  */
      yytoken = YYTRANSLATE (yychar);
      yydestruct ("Cleanup: discarding lookahead",
                  yytoken, &yylval, &yylloc, ctx);
    }
  /* Do not reclaim the symbols of the rule whose action triggered
     this YYABORT or YYACCEPT.  */
  YYPOPSTACK (yylen);
  YY_STACK_PRINT (yyss, yyssp);
  while (yyssp != yyss)
    {
      yydestruct ("Cleanup: popping",
                  YY_ACCESSING_SYMBOL (+*yyssp), yyvsp, yylsp, ctx);
      YYPOPSTACK (1);
    }
#ifndef yyoverflow
  if (yyss != yyssa)
    YYSTACK_FREE (yyss);
#endif
  if (yyes != yyesa)
    YYSTACK_FREE (yyes);

  return yyresult;
}

#line 292 "grammar/parser.y"


/* ---- syntax error messages -----------------------------------------------------------
 * Tokens are named as the user wrote them ("identifier 'plate'", "'connect'", "end of
 * file"). The expected tokens are condensed: expression starters become "an expression",
 * statement starters "a statement", and tokens that would only continue what is already
 * there (operators, '.', a unit) are left out when something else is expected too. */

static int is(yysymbol_kind_t kind, const char *name)
{
	return strcmp(yysymbol_name(kind), name) == 0;
}

static int is_expression_start(yysymbol_kind_t k)
{
	return k == YYSYMBOL_NUMBER || k == YYSYMBOL_UNIT || k == YYSYMBOL_IDENT || is(k, "'('")
	    || is(k, "'['") || is(k, "'-'") || is(k, "'+'") || k == YYSYMBOL_STRING;
}

static int is_statement_start(yysymbol_kind_t k)
{
	switch (k) {
	case YYSYMBOL_PARAM: case YYSYMBOL_INCLUDE: case YYSYMBOL_MODULE: case YYSYMBOL_INSTANCE:
	case YYSYMBOL_CONNECT: case YYSYMBOL_CLAMP: case YYSYMBOL_MOTOR: case YYSYMBOL_PORT:
	case YYSYMBOL_INPUT: case YYSYMBOL_OUTPUT: case YYSYMBOL_ANALYSIS: case YYSYMBOL_FRAME:
	case YYSYMBOL_WIRE: case YYSYMBOL_FREE: case YYSYMBOL_FOR: case YYSYMBOL_IDENT:
		return 1;
	default:
		return 0;
	}
}

static int is_field_keyword(yysymbol_kind_t k)
{
	return k == YYSYMBOL_AT || k == YYSYMBOL_FRAME || k == YYSYMBOL_INPUT || k == YYSYMBOL_OUTPUT
	    || k == YYSYMBOL_PORT || k == YYSYMBOL_ON;
}

static int is_continuation(yysymbol_kind_t k)
{
	return k == YYSYMBOL_UNIT || is(k, "'.'") || is(k, "'+'") || is(k, "'-'") || is(k, "'*'")
	    || is(k, "'/'") || is(k, "'^'") || is(k, "':'") || is(k, "'('") || is(k, "'['");
}

/* Appends a quoted token name ("'param'", "';'") or a description of a token class. */
static void describe_kind(char *buf, size_t size, yysymbol_kind_t k)
{
	const char *name = yysymbol_name(k);
	switch (k) {
	case YYSYMBOL_IDENT: snprintf(buf, size, "a name"); break;
	case YYSYMBOL_NUMBER: snprintf(buf, size, "a number"); break;
	case YYSYMBOL_STRING: snprintf(buf, size, "a string"); break;
	case YYSYMBOL_UNIT: snprintf(buf, size, "a unit"); break;
	case YYSYMBOL_YYEOF: snprintf(buf, size, "end of file"); break;
	default:
		snprintf(buf, size, name[0] == '\'' ? "%s" : "'%s'", name);
	}
}

/* The lookahead as written: kind and text, truncated if long. */
static void describe_token(char *buf, size_t size, const ParseCtx *ctx, yysymbol_kind_t k,
                           const Span *span)
{
	int len = span->last_offset - span->first_offset;
	const char *text = ctx->src + span->first_offset;
	const char *more = len > 40 ? "..." : "";
	if (len > 40)
		len = 40;
	switch (k) {
	case YYSYMBOL_YYEOF: snprintf(buf, size, "end of file"); break;
	case YYSYMBOL_IDENT: snprintf(buf, size, "identifier '%.*s%s'", len, text, more); break;
	case YYSYMBOL_NUMBER: snprintf(buf, size, "number '%.*s%s'", len, text, more); break;
	case YYSYMBOL_UNIT: snprintf(buf, size, "unit '%.*s%s'", len, text, more); break;
	case YYSYMBOL_STRING: snprintf(buf, size, "string %.*s%s", len, text, more); break;
	default: snprintf(buf, size, "'%.*s%s'", len, text, more);
	}
}

/* Writes "x, y or z" for the condensed expected set (empty when that is still more than
 * five things); *semicolon says whether ';' is among them. */
static void describe_expected(char *buf, size_t size, const yysymbol_kind_t *exp, int n,
                              int *semicolon)
{
	int expression = 0, statement = 0, name = 0, other = 0;
	for (int i = 0; i < n; i++) {
		expression |= exp[i] == YYSYMBOL_NUMBER;
		statement |= exp[i] == YYSYMBOL_PARAM;
		name |= exp[i] == YYSYMBOL_IDENT;
	}
	/* Where a name may start an item or a statement, so may an empty `;`: not worth saying. */
	int keep[YYNTOKENS];
	for (int i = 0; i < n; i++) {
		yysymbol_kind_t e = exp[i];
		keep[i] = !(expression && is_expression_start(e)) && !(statement && is_statement_start(e))
		       && !(name && (is_field_keyword(e) || is(e, "';'"))) && e != YYSYMBOL_YYEOF
		       && e != YYSYMBOL_START_EXPR;
		other |= keep[i] && !is_continuation(e);
	}
	const char *part[YYNTOKENS + 2];
	char names[YYNTOKENS][24];
	int k = 0;
	if (expression)
		part[k++] = "an expression";
	if (statement)
		part[k++] = "a statement";
	*semicolon = 0;
	for (int i = 0; i < n; i++) {
		if (!keep[i] || ((other || expression || statement) && is_continuation(exp[i])))
			continue;
		*semicolon |= is(exp[i], "';'");
		describe_kind(names[i], sizeof names[i], exp[i]);
		part[k++] = names[i];
	}
	buf[0] = '\0';
	if (k > 5)
		return;
	size_t used = 0;
	for (int i = 0; i < k && used < size; i++) {
		const char *sep = i == 0 ? "" : i == k - 1 ? " or " : ", ";
		used += (size_t)snprintf(buf + used, size - used, "%s%s", sep, part[i]);
	}
}

/* `conect a -- b;` reads as the element `conect a` until '{' is missing: when a
 * statement-level `NAME NAME` lacks its '{' and the first name is close to a keyword,
 * say so. */
static void suggest_keyword(ParseCtx *ctx, const yysymbol_kind_t *exp, int n)
{
	static const char *const keywords[] = { "param", "include", "module", "instance", "connect", "wire",
		"clamp", "motor", "port", "input", "output", "analysis", "frame", "free", "for" };
	const LexToken *first = &ctx->tok[2], *second = &ctx->tok[1];
	int in_block = ctx->n_open > 0 && ctx->open[ctx->n_open - 1].block;
	if (n != 1 || !is(exp[0], "'{'") || in_block || first->kind != TOK_IDENT
	    || second->kind != TOK_IDENT)
		return;
	int len = first->span.last_offset - first->span.first_offset;
	char *word = arena_strndup(ctx->arena, ctx->src + first->span.first_offset, (size_t)len);
	const char *near = diag_nearest(word, keywords, (int)(sizeof keywords / sizeof *keywords));
	Loc loc = ast_loc(ctx, first->span);
	if (near)
		diag_note(ctx->diag, &loc, "'%s' is not a keyword: did you mean '%s'?", word, near);
}

static int yyreport_syntax_error(const yypcontext_t *yyctx, ParseCtx *ctx)
{
	if (ctx->aborted)
		return 0;
	yysymbol_kind_t got = yypcontext_token(yyctx);
	const Span *at = yypcontext_location(yyctx);
	if (got == YYSYMBOL_YYEOF && ctx->n_open > 0) {
		ast_report_unclosed(ctx, *at);
		return 0;
	}
	yysymbol_kind_t exp[YYNTOKENS];
	int n = yypcontext_expected_tokens(yyctx, exp, YYNTOKENS);
	char want[256], what[96];
	int wants_semicolon;
	describe_expected(want, sizeof want, exp, n < 0 ? 0 : n, &wants_semicolon);
	describe_token(what, sizeof what, ctx, got, at);
	const Span *prev = &ctx->tok[1].span;
	Loc loc = ast_loc(ctx, *at);
	if (got == YYSYMBOL_IDENT && ctx->tok[1].kind == TOK_NUMBER && prev->last_line == at->first_line) {
		/* a name right after a number can only have been meant as its unit */
		int len = at->last_offset - at->first_offset;
		diag_error(ctx->diag, &loc, "unknown unit '%.*s' (units: m mm cm km um, kg g, s ms us min h, "
		           "N mN, rad mrad urad deg, Hz kHz rpm, and products such as N*m/rad)",
		           len > 40 ? 40 : len, ctx->src + at->first_offset);
		return 0;
	}
	if (wants_semicolon && got != YYSYMBOL_YYEOF && prev->file && at->first_line > prev->last_line) {
		/* A ';' missing at the end of a line: point there, not at the next line. */
		Loc end = { prev->file, prev->last_line, prev->last_column, 1 };
		int len = at->last_offset - at->first_offset;
		diag_error(ctx->diag, &end, "syntax error: expected ';' before '%.*s%s'",
		           len > 40 ? 40 : len, ctx->src + at->first_offset, len > 40 ? "..." : "");
		return 0;
	}
	if (want[0])
		diag_error(ctx->diag, &loc, "syntax error: unexpected %s, expected %s", what, want);
	else
		diag_error(ctx->diag, &loc, "syntax error: unexpected %s", what);
	suggest_keyword(ctx, exp, n);
	for (int i = 0; got == YYSYMBOL_UNIT && i < n; i++)
		if (exp[i] == YYSYMBOL_IDENT)
			diag_note(ctx->diag, &loc, "unit names (m, s, g, N, h, ...) are reserved: "
			          "they cannot be used as names");
	return 0;
}

/* Bison calls this only when its stack is full, which only deep nesting can cause. */
static void yyerror(const Span *span, ParseCtx *ctx, const char *msg)
{
	if (ctx->aborted)
		return;
	Loc loc = ast_loc(ctx, *span);
	if (strcmp(msg, "memory exhausted") == 0)
		diag_error(ctx->diag, &loc, "expression nested too deeply (limit %d)", PARSE_MAX_DEPTH);
	else
		diag_error(ctx->diag, &loc, "%s", msg);
}

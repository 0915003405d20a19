/* A Bison parser, made by GNU Bison 3.8.2.  */

/* Bison interface for Yacc-like parsers in C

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

/* DO NOT RELY ON FEATURES THAT ARE NOT DOCUMENTED in the manual,
   especially those whose name start with YY_ or yy_.  They are
   private implementation details that can be changed or removed.  */

#ifndef YY_YY_BUILD2_GEN_PARSER_H_INCLUDED
# define YY_YY_BUILD2_GEN_PARSER_H_INCLUDED
/* Debug traces.  */
#ifndef YYDEBUG
# define YYDEBUG 0
#endif
#if YYDEBUG
extern int yydebug;
#endif
/* "%code requires" blocks.  */
#line 8 "grammar/parser.y"

#include "ast_build.h"

#line 53 "build2/gen/parser.h"

/* Token kinds.  */
#ifndef YYTOKENTYPE
# define YYTOKENTYPE
  enum yytokentype
  {
    TOK_YYEMPTY = -2,
    TOK_YYEOF = 0,                 /* "end of file"  */
    TOK_YYerror = 256,             /* error  */
    TOK_YYUNDEF = 257,             /* "invalid token"  */
    TOK_START_EXPR = 258,          /* "start of expression"  */
    TOK_IDENT = 259,               /* "name"  */
    TOK_NUMBER = 260,              /* "number"  */
    TOK_STRING = 261,              /* "string"  */
    TOK_UNIT = 262,                /* "unit"  */
    TOK_PARAM = 263,               /* "param"  */
    TOK_INCLUDE = 264,             /* "include"  */
    TOK_MODULE = 265,              /* "module"  */
    TOK_INSTANCE = 266,            /* "instance"  */
    TOK_CONNECT = 267,             /* "connect"  */
    TOK_CLAMP = 268,               /* "clamp"  */
    TOK_MOTOR = 269,               /* "motor"  */
    TOK_PORT = 270,                /* "port"  */
    TOK_INPUT = 271,               /* "input"  */
    TOK_OUTPUT = 272,              /* "output"  */
    TOK_ANALYSIS = 273,            /* "analysis"  */
    TOK_FRAME = 274,               /* "frame"  */
    TOK_AT = 275,                  /* "at"  */
    TOK_ROTATE = 276,              /* "rotate"  */
    TOK_MATE = 277,                /* "mate"  */
    TOK_ON = 278,                  /* "on"  */
    TOK_WIRE = 279,                /* "wire"  */
    TOK_FREE = 280,                /* "free"  */
    TOK_FOR = 281,                 /* "for"  */
    TOK_UNCERTAIN = 282,           /* "uncertain"  */
    TOK_VARYING = 283,             /* "varying"  */
    TOK_DASHDASH = 284,            /* "--"  */
    TOK_ARROW = 285                /* "->"  */
  };
  typedef enum yytokentype yytoken_kind_t;
#endif

/* Value type.  */
#if ! defined YYSTYPE && ! defined YYSTYPE_IS_DECLARED
union YYSTYPE
{
#line 57 "grammar/parser.y"

	const char *str;
	Number number;
	Expr *expr;
	Path *path;
	Item *item;
	Stmt *stmt;
	Arg *arg;
	ArgList *args;
	Placement *placement;
	PlacementList *placements;
	Selection *sel;

#line 114 "build2/gen/parser.h"

};
typedef union YYSTYPE YYSTYPE;
# define YYSTYPE_IS_TRIVIAL 1
# define YYSTYPE_IS_DECLARED 1
#endif

/* Location type.  */
typedef Span YYLTYPE;




int yyparse (ParseCtx *ctx);


#endif /* !YY_YY_BUILD2_GEN_PARSER_H_INCLUDED  */

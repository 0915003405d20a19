/* status.c — pn_strerror: the text for every status code a libportnet function returns. */
#include "portnet.h"

const char *pn_strerror(int status)
{
	switch (status) {
	case PN_OK:        return "success";
	case PN_EARG:      return "bad argument (size, index or NULL pointer)";
	case PN_ENOMEM:    return "out of memory";
	case PN_ESINGULAR: return "channel inversion: the D block of the channel is singular";
	case PN_EILLPOSED: return "interconnection is ill-posed: I - D M is singular (algebraic loop)";
	case PN_ELAPACK:   return "a LAPACK routine failed to converge";
	case PN_EPOLE:     return "frequency lies on a pole: j*omega*I - A is singular";
	case PN_ECERT:     return "mu certificate rejected: its matrix inequality does not hold";
	default:           return "unknown status";
	}
}

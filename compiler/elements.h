/* elements.h — the state-space port model of each element in a chosen form.
 *
 * Signals: an element with n signal ports (element_signal_ports) has a pn_ss with
 * nu = ny = 6 n; port k owns inputs and outputs 6k .. 6k+5. A port in role ACC takes the
 * port's acceleration q'' (input) and gives the wrench W (output); a port in role WRENCH
 * takes W and gives q''. W is always the wrench applied TO the element at that port by what
 * it is connected to, reduced at the port point; q'' = [linear; angular] inertial acceleration
 * of the port point; global axes (docs/MODEL.md §0).
 * Every form is obtained from the element's direct TITOP model (one ACC port, the parent) by
 * channel inversion (docs/MODEL.md §1), never written by hand. */
#ifndef PORTNET_ELEMENTS_H
#define PORTNET_ELEMENTS_H

#include "netlist.h"
#include "portnet.h"

enum { ROLE_WRENCH = 0, ROLE_ACC = 1 };

/* Names of the 6 DOFs of a port, translations then rotations: x y z rx ry rz. */
extern const char *const elements_dof_names[6];

typedef struct {
	int kept_dof[6];      /* springs: local DOFs carried as states (K, C not all zero) */
	int n_kept;
	int inverted_port;    /* port whose channel was inverted, -1 if none */
	double rcond;         /* of that inversion */
} ElementForm;

/* Builds element e's model with the given port roles (roles[k] for each signal port).
 * Springs need ROLE_ACC on both ports; rigid elements at most one ROLE_ACC port.
 * *sys is created; returns a pn status (PN_ESINGULAR names a singular inversion). */
int elements_model(const Element *e, const unsigned char *roles, pn_ss *sys, ElementForm *form);

/* The direct model elements_model starts from (no channel inverted yet), and the port whose
 * channel it then inverts (*invert_at, -1: none): for the linear-fractional representation
 * (lfr.c), which inverts the channel itself after pulling the parameters out. */
int elements_direct_model(const Element *e, const unsigned char *roles, pn_ss *sys, ElementForm *form,
                          int *invert_at);

/* Names of an element's states (arena), in the order elements_model puts them. */
void elements_state_names(Arena *arena, const Element *e, const ElementForm *form, const char **names);

/* The 6 x channels map of a source onto element `target`'s load wrench (column-major,
 * 6 rows): the wrench at the target's CoM per unit of each channel. Returns 0 if the
 * source does not act on target. */
int elements_source_load_map(const Netlist *net, const Source *src, int target, double *map);

#endif

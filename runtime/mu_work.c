/* mu_work.c — the work sizes of the pn_mu_* and pn_worst_* families: the most any call of
 * the family carves (each call, given work = NULL, allocates only its own need). Above
 * every mu file in the object graph, so that none of them depends on another's size. */
#include "mu.h"

static size_t larger(size_t a, size_t b) { return a > b ? a : b; }

size_t pn_mu_work_size(int n_blocks, const pn_mu_block *blocks)
{
	pni_mu_layout L;
	size_t layout = pni_mu_layout_size(n_blocks, blocks, 0, &L);
	if (!layout)
		return 0;
	size_t need = larger(pni_mu_check_need(L.n), pni_mu_upper_need(&L));
	need = larger(need, pni_mu_lower_need(&L));
	return layout + larger(need, pni_mu_slicot_need(&L));
}

size_t pn_worst_work_size(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in)
{
	pni_mu_layout L;
	size_t upper = pni_mu_worst_need(n_blocks, blocks, n_out, n_in);
	size_t layout = pni_mu_layout_size(n_blocks, blocks, 0, &L);
	if (!upper || !layout)
		return 0;
	return larger(upper, layout + pni_mu_worst_lower_need(&L, n_out, n_in));
}

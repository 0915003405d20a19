/* model.c — releasing an assembled model (model.h). */
#include "model.h"

#include <string.h>

void model_free(Model *model)
{
	pn_ss_destroy(&model->sys);
	memset(model, 0, sizeof *model);
}

# Synthetic scenes and rigs: see issue 7.

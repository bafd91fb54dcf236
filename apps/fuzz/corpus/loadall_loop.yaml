,modeldel:

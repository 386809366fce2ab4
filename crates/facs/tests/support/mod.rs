pub(crate) mod mutate;

//! ZMP preview control on the cart-table model (Kajita et al., ICRA 2003).
